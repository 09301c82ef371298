#!/usr/bin/env bash
# The TX2 check: cross-builds adit for aarch64 Linux with Debian's g++-aarch64-linux-gnu
# (preset cross-aarch64, cmake/toolchains/aarch64-linux-gnu.cmake) and runs the unit tests
# under qemu-user-static. Tests labelled "host_only" (tests/CMakeLists.txt: SCHED_FIFO and
# real-time timing, RouDi, scipy, long soaks) are left out: user-mode QEMU neither
# emulates the target's scheduling nor its timing; so is ProcStats.SelfSnapshot... (qemu
# fakes /proc/self/stat: page-fault counts read 0).
#
# Usage: tools/scripts/cross_aarch64.sh [--no-install] [--build-only] [--fast] [ctest args...]
#   --no-install  fail instead of installing missing packages (otherwise, as root, it
#                 installs them: idempotent, nothing happens when all are present)
#   --build-only  configure and build, run no test
#   --fast        CI's set (test preset cross-aarch64-fast): also leaves out the tests
#                 labelled "qemu_slow" and the Moving AI optimal-length sets (~40 min
#                 under qemu together, ~2 min for the rest)
#   ctest args    passed on, e.g. -R astar_test
# Environment: ADIT_WERROR (default ON) as in every preset; JOBS (default 2).
# Exit status: non-zero when installing, configuring, building or any test fails; the
# last line printed is ctest's own summary.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
src="$(cd "${here}/../.." && pwd)"
build="${src}/build/cross-aarch64"
triple=aarch64-linux-gnu
qemu=/usr/bin/qemu-aarch64-static
install=1
build_only=0
test_preset=cross-aarch64
ctest_args=()
for arg in "$@"; do
  case "${arg}" in
    --no-install) install=0 ;;
    --build-only) build_only=1 ;;
    --fast) test_preset=cross-aarch64-fast ;;
    -h|--help) sed -n '2,19p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) ctest_args+=("${arg}") ;;
  esac
done
export ADIT_WERROR="${ADIT_WERROR:-ON}"
jobs="${JOBS:-2}"

# --- Packages: the cross compiler, the emulator, and the target's libraries through
# Debian multiarch (":arm64"). Eigen and nlohmann-json are header-only (Arch: all) and
# shared with the host; so are toml++'s headers (the build uses its header-only mode, so
# no arm64 libtomlplusplus is linked). yaml-cpp is compiled, and libyaml-cpp-dev is not
# Multi-Arch: same (its amd64 and arm64 copies cannot be installed together): the host's
# libyaml-cpp-dev gives the headers, libyaml-cpp0.7:arm64 the library the build links.
host_pkgs=(cmake make g++-${triple} qemu-user-static libeigen3-dev googletest
           nlohmann-json3-dev libtomlplusplus-dev libyaml-cpp-dev)
target_pkgs=(libpng-dev:arm64 zlib1g-dev:arm64 libgtest-dev:arm64 libyaml-cpp0.7:arm64)
missing=()
for p in "${host_pkgs[@]}" "${target_pkgs[@]}"; do
  if ! dpkg-query -W -f='${Status}' "${p}" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("${p}")
  fi
done
if ((${#missing[@]})); then
  if ((install == 0)) || [[ "$(id -u)" != 0 ]]; then
    echo "cross_aarch64: missing packages: ${missing[*]} (run as root without --no-install)" >&2
    exit 2
  fi
  echo "cross_aarch64: installing ${missing[*]}"
  if ! dpkg --print-foreign-architectures | grep -qx arm64; then
    dpkg --add-architecture arm64
  fi
  apt-get update -q
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
for tool in "${triple}-g++" "${qemu}"; do
  command -v "${tool}" >/dev/null || { echo "cross_aarch64: ${tool} not found" >&2; exit 2; }
done

# --- Configure and build (the whole tree without DDS and benchmarks: adit and the tests).
cd "${src}"
t0=$(date +%s)
cmake --preset cross-aarch64 -DADIT_QEMU_AARCH64="${qemu}" >/dev/null
cmake --build --preset cross-aarch64 -j "${jobs}"
t1=$(date +%s)
echo "cross_aarch64: configure + build took $((t1 - t0)) s"
# ELF e_machine (offset 18) is 183 for aarch64.
[[ "$(od -An -tu2 -j18 -N2 "${build}/bin/adit" | tr -d ' ')" == 183 ]] \
  || { echo "cross_aarch64: ${build}/bin/adit is not an aarch64 executable" >&2; exit 1; }
((build_only)) && exit 0

# --- Tests under qemu. The tests that start the adit program as a child reach it through
# ADIT_BIN (the test preset's environment): a host shell script that runs it under qemu,
# since this machine has no binfmt_misc registration for aarch64. LD_LIBRARY_PATH as in
# the toolchain file's emulator: loader and libc.so.6 of one glibc build, or the first
# thread start spins forever.
cat > "${build}/adit-qemu" <<WRAP
#!/bin/sh
exec "${qemu}" -L /usr/${triple} -E LD_LIBRARY_PATH=/usr/${triple}/lib "${build}/bin/adit" "\$@"
WRAP
chmod +x "${build}/adit-qemu"
"${build}/adit-qemu" --help >/dev/null 2>&1 \
  || { echo "cross_aarch64: ${build}/bin/adit does not start under ${qemu}" >&2; exit 1; }

set +e
ctest --preset "${test_preset}" -j "${jobs}" ${ctest_args[@]+"${ctest_args[@]}"} 2>&1 | tee "${build}/ctest.log"
rc=${PIPESTATUS[0]}
set -e
t2=$(date +%s)
all=$(ctest --test-dir "${build}" -N | sed -n 's/^Total Tests: //p')
ran=$(ctest --preset "${test_preset}" -N | sed -n 's/^Total Tests: //p')
echo "cross_aarch64: tests under qemu (preset ${test_preset}) took $((t2 - t1)) s;" \
  "$((all - ran)) of ${all} test cases not run here (host_only: $(ctest --test-dir "${build}" -N \
  -L host_only | sed -n 's/^Total Tests: //p'))"
# ctest's summary line last, for the CI log reader.
grep -E '^[0-9]+% tests passed' "${build}/ctest.log" | tail -1
exit "${rc}"
