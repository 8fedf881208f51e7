"""Builds delmesh._delmesh with the project's CMake (-DDELMESH_PYTHON=ON) for
`pip install .`; the metadata is in pyproject.toml. Environment:
DELMESH_CMAKE_ARGS adds configure arguments, DELMESH_BUILD_JOBS sets -j."""

import os
import pathlib
import shutil
import subprocess
import sys

from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

ROOT = pathlib.Path(__file__).resolve().parent


class CMakeExtension(Extension):
    def __init__(self, name):
        super().__init__(name, sources=[])


class CMakeBuild(build_ext):
    def build_extension(self, ext):
        build = pathlib.Path(self.build_temp).resolve() / "cmake"
        args = [
            "-S", str(ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
            "-DDELMESH_PYTHON=ON", "-DDELMESH_BUILD_APP=OFF", "-DDELMESH_BUILD_TESTS=OFF",
            "-DDELMESH_BUILD_BENCH=OFF", f"-DPython3_EXECUTABLE={sys.executable}",
        ]
        if shutil.which("ninja"):
            args += ["-G", "Ninja"]
        if shutil.which("ccache"):
            args += ["-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"]
        args += os.environ.get("DELMESH_CMAKE_ARGS", "").split()
        subprocess.run(["cmake", *args], check=True)
        jobs = os.environ.get("DELMESH_BUILD_JOBS", str(os.cpu_count() or 1))
        subprocess.run(["cmake", "--build", str(build), "--target", "delmesh_python", "-j", jobs],
                       check=True)
        built = next((build / "python" / "delmesh").glob("_delmesh*.so"))
        target = pathlib.Path(self.get_ext_fullpath(ext.name))
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(built, target)


# Not build/: that is the CMake build folder of the README.
(ROOT / "build-pip").mkdir(exist_ok=True)
setup(ext_modules=[CMakeExtension("delmesh._delmesh")], cmdclass={"build_ext": CMakeBuild},
      options={"build": {"build_base": "build-pip"}, "egg_info": {"egg_base": "build-pip"}})
