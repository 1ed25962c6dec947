#!/usr/bin/env bash
# tools/apt_ensure.sh CMD=PACKAGE...  -- make sure each command exists, installing its Debian
# package when it is missing. Exit 0 when all are there, 77 (with the reason) when they are missing
# and cannot be installed here (not root, no apt-get, or the install failed).
set -uo pipefail
missing=()
for pair in "$@"; do
    command -v "${pair%%=*}" >/dev/null 2>&1 || missing+=("${pair##*=}")
done
((${#missing[@]} == 0)) && exit 0
pkgs="$(printf '%s\n' "${missing[@]}" | sort -u | tr '\n' ' ')"
if [[ $(id -u) -ne 0 ]]; then
    echo "[apt_ensure] missing Debian packages: $pkgs-- not root, so not installing them (run as root, or: sudo apt-get install -y $pkgs)"
    exit 77
fi
command -v apt-get >/dev/null || { echo "[apt_ensure] missing packages $pkgs and no apt-get here"; exit 77; }
echo "[apt_ensure] installing $pkgs"
export DEBIAN_FRONTEND=noninteractive
if ! { apt-get update -qq && apt-get install -y -qq $pkgs >/dev/null; }; then
    echo "[apt_ensure] apt-get could not install $pkgs (no package mirror reachable?)"
    exit 77
fi
for pair in "$@"; do
    command -v "${pair%%=*}" >/dev/null 2>&1 || { echo "[apt_ensure] '${pair%%=*}' still missing after installing ${pair##*=}"; exit 77; }
done
