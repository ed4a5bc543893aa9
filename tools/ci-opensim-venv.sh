#!/usr/bin/env bash
# The Python of the OpenSim reader test (python/tests/test_opensim.py, CTest
# python.opensim): a venv over Debian's site packages in BUILD/opensim-venv holding
# OpenSim 4.6's wheel from PyPI (about 72 MB, its own libraries inside).
#   tools/ci-opensim-venv.sh [BUILD_DIR]      (default: build next to the sources)
# A venv, not pip --user or --break-system-packages: Debian 12's python3 is "externally
# managed" (PEP 668), and the wheel needs NumPy 2, which would shadow Debian's NumPy
# 1.24 that pandas, matplotlib and the kneesim module are built against; in the venv
# only this test sees it (docs/python.md). Does nothing when opensim already imports.
set -euo pipefail
src="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$src/build}"
venv="$build/opensim-venv"
if [ -x "$venv/bin/python3" ] && "$venv/bin/python3" -c "import opensim" 2>/dev/null; then
  echo "ci-opensim-venv: opensim present in $venv"
  exit 0
fi
mkdir -p "$build"
/usr/bin/python3 -m venv --system-site-packages "$venv"
# pip warns that Debian's scipy wants NumPy < 1.27; nothing in this venv uses scipy.
"$venv/bin/pip" install --quiet --disable-pip-version-check "opensim==4.6"
"$venv/bin/python3" -c "import opensim; print('ci-opensim-venv: opensim', opensim.__version__, 'in $venv')"
