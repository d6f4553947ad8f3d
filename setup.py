# SPDX-License-Identifier: BSD-3-Clause
# setup.py - the extension of the pip build (pyproject.toml holds the metadata): delayswarm._core
# from python/delayswarm/_core.c with the C library's sources compiled into it, so that the wheel
# needs no libdelayswarm.so of its own. The sources, the layers' include folders, the version and
# the compiler flags that keep results bit-identical are those of CMakeLists.txt, read from it
# (DS_LAYERS, project(VERSION), DS_FP), so that the two builds cannot drift apart; the
# dependencies' flags come from pkg-config, as in CMake (Debian: libhdf5-dev libplplot-dev
# libcerf-dev liblapacke-dev librandom123-dev).
import os
import re
import shlex
import subprocess
import sys
from glob import glob

import numpy
from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = os.path.dirname(os.path.abspath(__file__))
DEPS = ["hdf5", "plplot", "libcerf", "lapacke"]


def cmake_setting(pattern):
    """The first group of PATTERN in CMakeLists.txt (the single source of the build settings)."""
    with open(os.path.join(HERE, "CMakeLists.txt"), encoding="utf-8") as f:
        m = re.search(pattern, f.read())
    if not m:
        sys.exit(f"setup.py: CMakeLists.txt has no match for {pattern!r}")
    return m.group(1)


def pkg_config(*args):
    try:
        out = subprocess.run(["pkg-config", *args, *DEPS], check=True, capture_output=True, text=True)
    except (OSError, subprocess.CalledProcessError) as e:
        sys.exit(f"setup.py: pkg-config {' '.join(args)} {' '.join(DEPS)} failed ({e}); Debian: "
                 "apt-get install pkg-config libhdf5-dev libplplot-dev libcerf-dev liblapacke-dev")
    return shlex.split(out.stdout)


VERSION = cmake_setting(r"project\(delayswarm\s+VERSION\s+([0-9.]+)")
LAYERS = cmake_setting(r"set\(DS_LAYERS\s+([^)]*)\)").split()
FP_FLAGS = cmake_setting(r"set\(DS_FP\s+([^)]*)\)").split()
sources = ["python/delayswarm/_core.c"]
for layer in LAYERS:
    sources += sorted(os.path.relpath(p, HERE) for p in glob(os.path.join(HERE, "src", layer, "*.c")))
cflags = pkg_config("--cflags")


class BuildExt(build_ext):
    """build_ext compiling the library's sources in parallel (one job per core) by default."""

    def finalize_options(self):
        super().finalize_options()
        if not self.parallel:
            self.parallel = os.cpu_count() or 1


core = Extension(
    "delayswarm._core",
    sources=sources,
    include_dirs=["include"] + [f"src/{layer}" for layer in LAYERS] + [numpy.get_include()]
    + [f[2:] for f in cflags if f.startswith("-I")],
    define_macros=[("_POSIX_C_SOURCE", "200809L"), ("DS_VERSION_STRING", f'"{VERSION}"')],
    # CMake's Release flags (-O3, no debug information) after Python's own, so that they win;
    # C11 as in CMake; the library's symbols hidden like those of libdelayswarm's objects.
    extra_compile_args=["-std=c11", "-O3", "-g0", "-fopenmp", "-fvisibility=hidden"] + FP_FLAGS
    + [f for f in cflags if not f.startswith("-I")],
    extra_link_args=["-fopenmp"] + pkg_config("--libs") + ["-lm"],
)

os.makedirs(os.path.join(HERE, "build-pip"), exist_ok=True)  # setup.cfg's egg_base must exist
setup(version=VERSION, ext_modules=[core], cmdclass={"build_ext": BuildExt})
