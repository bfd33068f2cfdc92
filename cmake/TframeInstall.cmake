# install() and the exported package, so find_package(tframe) works after
# `cmake --install`.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# One export set per package component (cmake/tframeConfig.cmake.in loads the ones asked
# for), and tframe::tframe (all of them) in its own.
install(TARGETS tframe EXPORT tframeCoreTargets)
install(TARGETS tframe_urdf EXPORT tframeUrdfTargets)
install(TARGETS tframe_serialize EXPORT tframeSerializeTargets)
install(TARGETS tframe_all EXPORT tframeTargets)
install(TARGETS tframe_cli)
install(DIRECTORY include/tframe DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
foreach(set tframeCoreTargets tframeUrdfTargets tframeSerializeTargets tframeTargets)
  install(EXPORT ${set} NAMESPACE tframe:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tframe)
endforeach()
configure_package_config_file(cmake/tframeConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/tframeConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tframe)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/tframeConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tframeConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/tframeConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tframe)
