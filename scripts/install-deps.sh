#!/usr/bin/env bash
# Installs the Debian packages rlnav builds with, only those that are missing (idempotent). The
# Python packages (PyPI) go into a venv: scripts/python-env.sh.
set -euo pipefail

packages=(
  g++ cmake ninja-build pkg-config git
  libbullet-dev libfcl-dev libeigen3-dev libyaml-cpp-dev libcli11-dev
  libopencv-dev zlib1g-dev
  # auditwheel's ELF patcher (scripts/build-wheel.sh)
  patchelf
  libgtest-dev libgmock-dev libbenchmark-dev
  # python3: the Python package and the fault-injection test (tests/tools/fault_injection.py)
  python3 python3-dev python3-venv
  # the fuzz preset: libFuzzer comes with clang's runtime libraries (Debian 12: clang 14)
  clang libclang-rt-14-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "rlnav: all build dependencies are installed"
  exit 0
fi

echo "rlnav: installing missing packages: ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
