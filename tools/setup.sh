#!/usr/bin/env bash
# Installs the Debian packages listed in tools/debian-packages.txt that are missing
# (run as root on Debian 12, or with sudo), then the PyPI packages of
# tools/python-requirements.txt into the source tree's .venv (a virtual environment
# that also sees Debian's Python packages). Installs nothing when everything is there.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
mapfile -t wanted < <(grep -vE '^\s*(#|$)' "$here/debian-packages.txt")
missing=()
for pkg in "${wanted[@]}"; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q 'install ok installed' || missing+=("$pkg")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#wanted[@]} Debian packages present"
else
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -q
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# The PyPI packages, in a virtual environment of Debian's interpreter: pip may not
# install into Debian 12's own Python (PEP 668), and the environment keeps them
# apart from it. kneesim's Python scripts find it there (apps/plot_command.cc).
venv="$here/../.venv"
requirements="$here/python-requirements.txt"
if [ ! -x "$venv/bin/python3" ]; then
  /usr/bin/python3 -m venv --system-site-packages "$venv"
fi
if ! cmp -s "$requirements" "$venv/kneesim-requirements.txt"; then
  "$venv/bin/python3" -m pip install -q --disable-pip-version-check -r "$requirements"
  cp "$requirements" "$venv/kneesim-requirements.txt"
fi
echo "setup: Python packages of $(basename "$requirements") present in $(cd "$venv" && pwd)"
