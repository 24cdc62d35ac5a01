"""pip install --no-build-isolation . into a virtual environment installs a package that works
outside the tree: its modules find covey's libraries beside themselves, not in the build."""
import os
import subprocess
import sys

import pytest


def test_pip_install_into_a_venv(tmp_path, source_dir):
    build = os.environ.get("COVEY_BUILD_DIR")
    if not build:
        pytest.skip("COVEY_BUILD_DIR (set by ctest) names the build to install from")
    venv = tmp_path / "venv"
    # Debian's numpy, setuptools and wheel serve the venv: nothing is downloaded.
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)], check=True)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["COVEY_BUILD"] = build
    subprocess.run([str(venv / "bin" / "pip"), "install", "-q", "--no-build-isolation", "--no-index", source_dir],
                   check=True, env=env, capture_output=True)
    code = ("import covey\n"
            "print(covey.__file__)\n"
            "print([l.split()[-1] for l in open('/proc/self/maps') if 'libcovey_env.so' in l][0])\n"
            "env = covey.make('rescue/grid')\n"
            "print(len(env.reset(seed=0)[0]))\n")
    out = subprocess.run([str(venv / "bin" / "python"), "-c", code], check=True, capture_output=True, text=True,
                         env=env, cwd=tmp_path).stdout.split()
    site = str(venv)
    assert out[0].startswith(site) and out[1].startswith(site), out
    assert out[2] == "3"
