#!/usr/bin/env bash
# Installs, from Debian's packages and only when missing, everything mrpp needs to build, test,
# draw figures, run the browser test, fuzz the loaders (clang-14 and its libFuzzer runtime) and
# lint (clang-tidy-14, scripts/lint.sh).
# Run as root on Debian 12. Safe to run again.
# The Python module needs pybind11-dev and python3-dev; its tests also use python3-pytest and
# python3-pandas (the module itself never needs pandas).
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-matplotlib python3-yaml
  pybind11-dev python3-dev python3-pytest python3-pandas
  parallel chromium
  clang-14 libclang-rt-14-dev clang-tidy-14
)
# Node.js and npm drive the browser test; keep a Node that is already installed.
command -v node >/dev/null 2>&1 || packages+=(nodejs)
command -v npm >/dev/null 2>&1 || packages+=(npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup: these Debian packages are missing and installing them needs root: ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
