#!/usr/bin/env bash
# Installs gearopt's build and run dependencies from Debian 12 packages (chromium: CI renders the
# report.html of a run headless, scripts/check_report.sh; a reader opens it in any browser; GNU parallel:
# CI runs a sharded bench through it, scripts/check_shards.sh). Idempotent:
# packages that are already present are skipped by apt-get, and the package index is refreshed only when a
# package is missing.
set -euo pipefail

packages=(
  build-essential cmake pkg-config clang-format
  libeigen3-dev libnlopt-cxx-dev libsuitesparse-dev libfftw3-dev
  catch2 libcli11-dev libtomlplusplus-dev nlohmann-json3-dev
  gnuplot-nox libopenblas0-pthread
  chromium fonts-dejavu-core
  libpagmo-dev python3 python3-numpy python3-sklearn
  parallel
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed" >&2
  exit 0
fi

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "install-deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done" >&2
