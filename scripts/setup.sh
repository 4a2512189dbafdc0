#!/usr/bin/env bash
# Installs the Debian 12 packages Plateau needs, only those that are missing, and says which.
# Run as root (or with sudo). Safe to run repeatedly: when everything is present it does nothing.
set -euo pipefail

PACKAGES=(
  cmake ninja-build g++ pkgconf
  libopenimageio-dev openimageio-tools
  libopencolorio-dev opencolorio-tools
  libopenexr-dev libimath-dev libpng-dev
  libvtk9-dev
  libembree-dev libtbb-dev
  libcli11-dev nlohmann-json3-dev
  libgtest-dev libbenchmark-dev
  xvfb xauth
  openmpi-bin libopenmpi-dev
  python3-nbformat jupyter-nbconvert jupyter-core
  git clang-format
  evolver-nox evolver-doc
  clang libfuzzer-14-dev libclang-rt-14-dev
  hyperfine povray
  libnlopt-cxx-dev libeigen3-dev
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} required Debian packages are already installed."
  exit 0
fi

echo "setup: installing ${#missing[@]} missing Debian package(s): ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO=sudo; else
    echo "setup: error: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; fi
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done."
