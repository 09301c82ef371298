#!/usr/bin/env bash
# Installs the Debian 12 packages adit needs to build, test and run. Idempotent: packages
# already installed are skipped, and apt-get runs only when something is missing.
# Run as root (or it re-runs itself through sudo).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev                       # poses and small vectors
  cyclonedds-dev cyclonedds-tools     # telemetry middleware + idlc
  iceoryx libiceoryx-posh-dev libiceoryx-hoofs-dev libiceoryx-binding-c-dev  # SHM + iox-roudi
  libgtest-dev googletest             # unit tests
  libbenchmark-dev                    # benchmarks
  libboost-dev                        # reference implementations in benchmarks (lockfree, graph)
  libpng-dev                          # map images and pictures
  nlohmann-json3-dev                  # every JSON file adit writes or reads
  libtomlplusplus-dev                 # the config file (TOML)
  libyaml-cpp-dev                     # map_server map YAML
  python3 python3-numpy python3-scipy python3-pil  # reference distance transforms in tests
  rt-tests stress-ng                  # cyclictest and load for profiling and soak runs
  clang libclang-rt-14-dev            # libFuzzer targets (tools/scripts/run_fuzzers.sh)
  g++-aarch64-linux-gnu qemu-user-static  # aarch64 cross-build and its tests (the arm64
                                          # libraries: tools/scripts/cross_aarch64.sh)
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages are installed"
  exit 0
fi

if [ "$(id -u)" -ne 0 ]; then
  exec sudo "$0" "$@"
fi

echo "install_deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -q
apt-get install -y -q --no-install-recommends "${missing[@]}"
