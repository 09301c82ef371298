#!/usr/bin/env bash
# The whole test suite, as a newcomer and CI run it: installs the Debian packages, builds
# the release preset and runs every test with ctest, then builds the ThreadSanitizer
# preset and runs the concurrency tests under it.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install_deps.sh
cmake --preset release
cmake --build --preset release
ctest --preset release
cmake --preset tsan
cmake --build --preset tsan
ctest --preset tsan
