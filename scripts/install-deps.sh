#!/usr/bin/env bash
# Installs every Debian package floatarm builds, tests and benchmarks with.
# Idempotent: packages already present are skipped by apt. Needs root (or sudo).
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  clang libclang-rt-dev
  libeigen3-dev libboost-dev libnlopt-cxx-dev
  nlohmann-json3-dev libcpp-httplib-dev libsqlite3-dev
  # PostgreSQL: libpq for the store's second backend, the 15 server for its
  # tests (each test run starts a private one; any default cluster the package
  # makes is left alone).
  libpq-dev postgresql-15 postgresql-common
  libgtest-dev libgmock-dev libbenchmark-dev
  libmujoco-dev libqhull-dev
  chromium
)
# The dashboard's build and browser tests need Node.js with npm; the machine
# usually has them (its own build, npm included), so Debian's come only when
# node is missing.
command -v node > /dev/null || packages+=(nodejs npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
echo "install-deps: installing ${missing[*]}"
"${sudo_cmd[@]}" apt-get update -q
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
