# install() and the exported package, so find_package(tframe) works after
# `cmake --install`.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS tframe EXPORT tframeTargets)
install(TARGETS tframe_cli)
install(DIRECTORY include/tframe DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT tframeTargets NAMESPACE tframe:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tframe)
configure_package_config_file(cmake/tframeConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/tframeConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tframe)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/tframeConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tframeConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/tframeConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tframe)
