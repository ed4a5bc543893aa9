"""The README's route to `import kneesim` in the system Python:
`cmake --install build --component python` puts the package into
PREFIX/lib/python3.X/dist-packages (with the default prefix /usr/local, a folder on
Debian's sys.path). Installed here into a scratch prefix, then imported from there by a
fresh interpreter that does not see the build tree."""

import os
import subprocess
import sys

import pytest


def test_the_installed_package_imports_and_runs(scratch):
    build = os.environ.get("KNEESIM_BUILD_DIR")
    cmake = os.environ.get("CMAKE_COMMAND", "cmake")
    if not build:
        pytest.fail("KNEESIM_BUILD_DIR is not set (run these tests through ctest)")
    prefix = scratch / "prefix"
    subprocess.run([cmake, "--install", build, "--component", "python", "--prefix", str(prefix)], check=True,
                   capture_output=True)
    site = prefix / "lib" / f"python{sys.version_info.major}.{sys.version_info.minor}" / "dist-packages"
    assert (site / "kneesim" / "__init__.py").is_file()
    assert (site / "kneesim" / "__init__.pyi").is_file()
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(site)
    code = ("import kneesim, sys; print(kneesim.__file__); "
            "run = kneesim.Model().run(kneesim.activity('knee-bend').head(3), progress=False); "
            "print(run.complete, run.samples)")
    result = subprocess.run([sys.executable, "-c", code], env=env, cwd=scratch, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    where, outcome = result.stdout.split("\n")[:2]
    assert where.startswith(str(site))
    assert outcome == "True 3"
