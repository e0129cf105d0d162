#!/usr/bin/env bash
# Installs the Debian packages the test suite needs beyond Python and Rust: OMPL 1.5.2 and the
# Boost libraries it links (the native OMPL anchor of `mrrt bench`, compiled by its tests with
# g++ and pkg-config). Does nothing when they are already there; uses sudo when not root.
set -euo pipefail
packages=(
  libompl-dev=1.5.2+ds1-1
  libboost-serialization-dev
  libboost-filesystem-dev
  libboost-system-dev
  pkg-config
  g++
)
missing=()
for p in "${packages[@]}"; do
  name=${p%%=*}
  dpkg-query -W -f='${Status}' "$name" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
sudo=""
[ "$(id -u)" -eq 0 ] || sudo=sudo
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "installed: ${missing[*]}"
