# Cross-building for aarch64 Linux with Debian's cross compiler and the arm64 multiarch
# packages (docs/building.md, "Cross-building for aarch64"; `make test-aarch64` installs
# them):
#   cmake -S . -B build-aarch64 -DCMAKE_TOOLCHAIN_FILE=cmake/aarch64-linux-gnu.cmake
# Libraries and their CMake packages come from /usr/lib/aarch64-linux-gnu (libtbb-dev:arm64,
# liburdfdom-dev:arm64, libgtest-dev:arm64, ...), headers of any architecture from
# /usr/include. Test programs run under qemu-aarch64 (qemu-user).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)

# The packages are found in the multiarch folders of the build machine's own root.
set(CMAKE_FIND_ROOT_PATH /)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
# cereal is headers only, but Debian's libcereal-dev cannot be installed for two
# architectures at once: its (architecture-free) package file of the build machine serves.
if(NOT DEFINED cereal_DIR)
  file(GLOB _tframe_cereal_dir /usr/lib/*-linux-gnu/cmake/cereal)
  if(_tframe_cereal_dir)
    list(GET _tframe_cereal_dir 0 _tframe_cereal_dir)
    set(cereal_DIR ${_tframe_cereal_dir} CACHE PATH "cereal's CMake package (headers only)")
  endif()
endif()

# Programs run under qemu-aarch64 with the multiarch loader (-L /): the loader must be
# the glibc of the libc.so.6 the multiarch libraries (libtbb) pull in. With the cross
# toolchain's loader (-L /usr/aarch64-linux-gnu, libc6-arm64-cross) the process mixes two
# glibc builds, and the first pthread_create (TBB's first worker) loops forever in the
# stack cache (docs/building.md).
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64;-L;/)
