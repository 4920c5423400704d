#!/usr/bin/env bash
# Set up a fresh machine for evofql: the Debian packages that headless rendering needs
# (when missing), a virtual environment in .venv, and the package with its test extras, the
# libraries that compute a run's numbers at the versions of constraints.txt.
# With --tests, also chromium, which the test of the HTML report renders the page in.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(libegl1 libgl1-mesa-dri libopengl0)
if [ "${1:-}" = "--tests" ]; then
  packages+=(chromium)
fi
missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" \
    || missing+=("$package")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" = 0 ]; then
    echo "installing ${missing[*]}"
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}"
  else
    echo "missing Debian packages for headless rendering: ${missing[*]}" >&2
    echo "run: sudo apt-get install ${missing[*]}" >&2
    exit 1
  fi
fi

python=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  "$python" -m venv .venv
fi
.venv/bin/python -m pip install --quiet --upgrade pip
# constraints.txt: the exact versions of the libraries that compute a run's numbers
.venv/bin/python -m pip install --quiet -e ".[test]" -c constraints.txt
