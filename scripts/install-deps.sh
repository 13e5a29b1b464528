#!/usr/bin/env bash
# Installs the Debian 12 packages the project needs, only those that are missing
# (as root, non-interactive). Safe to run again.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config git ccache
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libeigen3-dev liburdfdom-dev liburdfdom-headers-dev libyaml-cpp-dev libcli11-dev
  libspdlog-dev libfmt-dev libgtest-dev libgmock-dev libbenchmark-dev libsqlite3-dev sqlite3
  libopencv-dev libzstd-dev liblz4-dev zlib1g-dev cyclonedds-dev cyclonedds-tools libmsgpack-cxx-dev
  python3 python3-can python3-msgpack python3-matplotlib python3-yaml
  iproute2 xvfb procps libsystemd-dev dpkg-dev bc openssl
  libboost-dev nlohmann-json3-dev
  clang-14 libclang-rt-14-dev
  rt-tests linux-perf valgrind
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "install-deps: missing packages (${missing[*]}); run as root to install them" >&2
  exit 1
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
