"""`pip install --no-build-isolation .` (inside a virtual environment: Debian's pip refuses
system-wide installs) installs the covey Python package from a build of this tree: COVEY_BUILD
(default build/) must hold the built package (`make test`, or `cmake --build build --target
covey_python`). The wheel carries the package's Python files, its native modules and covey's
shared libraries, which the modules find beside themselves (docs/python.md)."""
import glob
import os
import shutil

from setuptools import Distribution, setup
from setuptools.command.build_py import build_py

HERE = os.path.dirname(os.path.abspath(__file__))
BUILD = os.path.abspath(os.path.join(HERE, os.environ.get("COVEY_BUILD", "build")))


class BuiltPackage(build_py):
    """The Python files, then the build's native modules and the covey libraries they link."""

    def run(self):
        super().run()
        built = os.path.join(BUILD, "python", "covey")
        modules = glob.glob(os.path.join(built, "_*.so"))
        if not modules:
            raise SystemExit(f"covey: no native module in {built}: build it first (make test, or "
                             f"cmake --build {BUILD} --target covey_python), or point COVEY_BUILD at a build")
        target = os.path.join(self.build_lib, "covey")
        for path in modules + glob.glob(os.path.join(BUILD, "libcovey_*.so")):
            shutil.copy2(path, target)


class BinaryDistribution(Distribution):
    def has_ext_modules(self):
        return True  # a platform wheel: it carries compiled modules


setup(
    name="covey",
    version="0.1.0",
    description="covey's cooperative multi-agent envs and trained policies from Python",
    packages=["covey"],
    package_dir={"covey": "python/covey"},
    python_requires=">=3.9",
    install_requires=["numpy"],
    cmdclass={"build_py": BuiltPackage},
    distclass=BinaryDistribution,
    zip_safe=False,
    options={"build": {"build_base": os.path.join(BUILD, "setuptools")},
             "egg_info": {"egg_base": os.path.join(BUILD, "setuptools")}},
)
