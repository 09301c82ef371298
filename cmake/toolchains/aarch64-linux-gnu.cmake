# Cross toolchain for the TX2 (aarch64 Linux) with Debian's g++-aarch64-linux-gnu and
# multiarch (":arm64") libraries in /usr/lib/aarch64-linux-gnu. The tests run through
# qemu-user-static, so ctest and gtest_discover_tests work on the x86 build machine.
# tools/scripts/cross_aarch64.sh installs what this file expects.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

set(ADIT_CROSS_TRIPLE aarch64-linux-gnu)
set(CMAKE_C_COMPILER ${ADIT_CROSS_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${ADIT_CROSS_TRIPLE}-g++)
# Debian multiarch: target libraries live in /usr/lib/aarch64-linux-gnu and their CMake
# package files in /usr/lib/aarch64-linux-gnu/cmake; architecture-independent packages
# (Eigen, googletest sources) in /usr/share and /usr/include. The root path stays "/" and
# the library architecture picks the aarch64 directories first.
set(CMAKE_LIBRARY_ARCHITECTURE ${ADIT_CROSS_TRIPLE})
set(CMAKE_FIND_ROOT_PATH /usr/${ADIT_CROSS_TRIPLE} /)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)

# Target binaries run under user-mode QEMU with the cross toolchain's loader and libc
# (-L). Override the emulator path with -DADIT_QEMU_AARCH64=... when it lives elsewhere.
#
# LD_LIBRARY_PATH: the loader comes from -L (/usr/aarch64-linux-gnu/lib, package
# libc6-arm64-cross), but without it the loader then finds libc.so.6 first in the
# multiarch /lib/aarch64-linux-gnu (package libc6:arm64, pulled in by libpng-dev:arm64).
# Debian updates libc6:arm64 with every point release and the cross package not (bookworm:
# 2.36-9+deb12u15 against 2.36-8cross1), and a loader and libc.so.6 of different builds
# share GLIBC_PRIVATE data: every process then spins forever inside its first
# pthread_create (seen as "hangs" of every test that starts a thread). Putting the cross
# libraries first makes loader, libc, libm, libstdc++ and libgcc_s one build; libpng and
# zlib still come from multiarch.
if(NOT DEFINED ADIT_QEMU_AARCH64)
  find_program(ADIT_QEMU_AARCH64 NAMES qemu-aarch64-static qemu-aarch64)
endif()
if(ADIT_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${ADIT_QEMU_AARCH64} -L /usr/${ADIT_CROSS_TRIPLE}
      -E LD_LIBRARY_PATH=/usr/${ADIT_CROSS_TRIPLE}/lib
      CACHE STRING "Runs aarch64 target binaries on the build machine" FORCE)
endif()
