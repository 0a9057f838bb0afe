"""Builds the model's C ABI library (crates/chahan-capi, `cargo build --release`) and puts it
inside the package, so `pip install ./python` from a clone is the whole installation.

The binding is ctypes over the C ABI: no CPython extension module, hence a wheel tagged
py3-none-<platform> that serves every CPython >= 3.9 (what abi3 gives a compiled extension).
"""

import importlib.util
import os
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py
from setuptools.dist import Distribution

try:
    from setuptools.command.bdist_wheel import bdist_wheel
except ImportError:  # setuptools < 70.1
    from wheel.bdist_wheel import bdist_wheel

HERE = Path(__file__).resolve().parent
WORKSPACE = HERE.parent


def _library_file_name() -> str:
    # From the package's own module, loaded by path: importing chahan would load the library.
    spec = importlib.util.spec_from_file_location("_library_name", HERE / "src" / "chahan" / "_library_name.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.library_file_name()


class BuildWithCargo(build_py):
    """build_py, then `cargo build --release -p chahan-capi` and the library copied in."""

    def run(self):
        super().run()
        cargo = os.environ.get("CARGO", "cargo")
        if shutil.which(cargo) is None:
            sys.exit("chahan: building the model needs Rust's cargo (https://rustup.rs) on PATH")
        target = Path(os.environ.get("CARGO_TARGET_DIR", WORKSPACE / "target"))
        subprocess.check_call(
            [cargo, "build", "--release", "-p", "chahan-capi", "--manifest-path", str(WORKSPACE / "Cargo.toml")],
            env={**os.environ, "CARGO_TARGET_DIR": str(target)},
        )
        built = target / "release" / _library_file_name()
        destination = Path(self.build_lib) / "chahan" / _library_file_name()
        destination.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(built, destination)


class PlatformWheel(bdist_wheel):
    """The wheel holds a native library: platform-specific, any Python 3."""

    def finalize_options(self):
        super().finalize_options()
        self.root_is_pure = False

    def get_tag(self):
        _, _, platform = super().get_tag()
        return "py3", "none", platform


class BinaryDistribution(Distribution):
    def has_ext_modules(self):
        return True


setup(cmdclass={"build_py": BuildWithCargo, "bdist_wheel": PlatformWheel}, distclass=BinaryDistribution)
