#!/usr/bin/env bash
# The whole test suite, as a newcomer and CI run it: installs the Debian packages, builds
# the release preset and runs every test with ctest, builds the ThreadSanitizer preset and
# runs the concurrency tests under it, then runs every libFuzzer target for a bounded time
# on its corpus (tools/scripts/run_fuzzers.sh; 10 s each here, 10 min each for a release),
# then cross-builds for aarch64 (the TX2) and runs the fast unit tests under qemu-user
# (tools/scripts/cross_aarch64.sh --fast: it installs the cross compiler, qemu and the
# arm64 libraries itself; what it leaves out and why: tests/CMakeLists.txt). First of all
# it builds memory/ and stages/ alone with their tests (preset core: no DDS, no platform,
# no tools), which proves the algorithms stand without the middleware.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install_deps.sh
cmake --preset core
cmake --build --preset core
ctest --preset core
cmake --preset release
cmake --build --preset release
ctest --preset release
cmake --preset tsan
cmake --build --preset tsan
ctest --preset tsan
tools/scripts/run_fuzzers.sh --seconds 10 --parallel 2
tools/scripts/cross_aarch64.sh --fast
