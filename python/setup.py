"""Builds the dtplan package with setuptools: the extension dtplan._dtplan from python/src
against the library's headers in ../include (Eigen, Boost, libccd and nlohmann/json from the
system), and the pure-Python files of python/dtplan.

    pip install --no-build-isolation ./python       (Debian: python3-pybind11, python3-numpy)

CMake builds the same extension with -DDTPLAN_BUILD_PYTHON=ON (python/CMakeLists.txt).
"""
import pathlib

from pybind11.setup_helpers import Pybind11Extension, build_ext
from setuptools import setup

HERE = pathlib.Path(__file__).resolve().parent
INCLUDE = HERE.parent / "include"
if not (INCLUDE / "dtplan" / "dtplan.hpp").exists():
    raise SystemExit(f"dtplan's headers not found in {INCLUDE}: build from the repository's python/ directory")

sources = sorted(str(p.relative_to(HERE)) for p in (HERE / "src").glob("*.cpp"))
extension = Pybind11Extension(
    "dtplan._dtplan",
    sources,
    include_dirs=[str(INCLUDE), "/usr/include/eigen3"],
    libraries=["ccd"],
    cxx_std=20,
    extra_compile_args=["-O3"],
)

setup(
    name="dtplan",
    version="0.1.0",
    description="Decision-theoretic planning with verified safety (Python bindings of the dtplan C++ library)",
    license="BSD-3-Clause",
    packages=["dtplan"],
    package_data={"dtplan": ["*.pyi", "py.typed"]},
    ext_modules=[extension],
    cmdclass={"build_ext": build_ext},
    install_requires=["numpy"],
    extras_require={"scipy": ["scipy"], "plots": ["matplotlib"]},
    python_requires=">=3.8",
    zip_safe=False,
)
