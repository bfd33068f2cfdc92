# The Python module: tframe/_tframe (pybind11) plus the pure-Python package around it,
# laid out in the build tree as ${PROJECT_BINARY_DIR}/python/tframe so that
# PYTHONPATH=${PROJECT_BINARY_DIR}/python imports it without installing.
set(TFRAME_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/tframe)

# NO_EXTRAS: no LTO (its serial link step of ~1 min on 2 cores buys nothing here: the
# kernels are in the tframe library, compiled apart) and no strip.
pybind11_add_module(_tframe NO_EXTRAS src/module.cpp src/archives.cpp src/robots.cpp src/trajectories.cpp src/graphs.cpp src/clouds.cpp src/errors.cpp)
target_link_libraries(_tframe PRIVATE tframe::tframe TBB::tbb)
set_target_properties(_tframe PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${TFRAME_PYTHON_PACKAGE_DIR})
tframe_warnings(_tframe)

# The pure-Python files, copied next to the compiled module at build time.
set(TFRAME_PYTHON_SOURCES tframe/__init__.py tframe/clouds.py tframe/dask.py)
foreach(f IN LISTS TFRAME_PYTHON_SOURCES)
  add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/python/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${f} ${PROJECT_BINARY_DIR}/python/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
  list(APPEND TFRAME_PYTHON_COPIED ${PROJECT_BINARY_DIR}/python/${f})
endforeach()
add_custom_target(tframe_python_files ALL DEPENDS ${TFRAME_PYTHON_COPIED})
add_dependencies(_tframe tframe_python_files)

# Installed into the interpreter's site-packages layout under CMAKE_INSTALL_PREFIX
# (Debian: lib/python3.X/dist-packages, which is on sys.path for the prefix /usr/local).
if(NOT DEFINED TFRAME_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${Python_EXECUTABLE} -c
      "import sysconfig; p = sysconfig.get_path('platlib', vars={'platbase': '/P', 'base': '/P'}); p = p[len('/P/'):]; print(p[len('local/'):] if p.startswith('local/') else p)"
    OUTPUT_VARIABLE _tframe_site OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(TFRAME_PYTHON_INSTALL_DIR ${_tframe_site} CACHE PATH
      "Where `cmake --install` puts the tframe Python package, relative to the prefix")
endif()
install(TARGETS _tframe LIBRARY DESTINATION ${TFRAME_PYTHON_INSTALL_DIR}/tframe)
install(FILES ${TFRAME_PYTHON_SOURCES} DESTINATION ${TFRAME_PYTHON_INSTALL_DIR}/tframe)

if(TFRAME_BUILD_TESTS)
  add_test(NAME python.pytest
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python.pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;TFRAME_CHRONO_DIR=${PROJECT_SOURCE_DIR}/tests/data/chrono;PYTHONDONTWRITEBYTECODE=1")
  # The install rule: the package lands in the site-packages layout under a scratch
  # prefix and imports from there.
  set(_prefix ${PROJECT_BINARY_DIR}/python-install-test)
  add_test(NAME python.install
    COMMAND ${CMAKE_COMMAND} -E env PYTHONDONTWRITEBYTECODE=1
            sh -c "rm -rf '${_prefix}' && '${CMAKE_COMMAND}' -DCMAKE_INSTALL_PREFIX='${_prefix}' -P '${CMAKE_CURRENT_BINARY_DIR}/cmake_install.cmake' >/dev/null && cd / && PYTHONPATH='${_prefix}/${TFRAME_PYTHON_INSTALL_DIR}' '${Python_EXECUTABLE}' -c \"import tframe, tframe.dask; assert tframe.__file__.startswith('${_prefix}/'), tframe.__file__; print((tframe.Frame(pos=(1, 2, 3)) >> tframe.Frame()).pos)\"")
  set_tests_properties(python.install PROPERTIES PASS_REGULAR_EXPRESSION "\\[1\\. 2\\. 3\\.\\]")
endif()
