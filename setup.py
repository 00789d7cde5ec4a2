"""The compiled force callback (slung_mj/model/_hotpath.c, see slung_mj/model/hotpath.py).

Everything else about the package is in pyproject.toml.  The extension is optional: where it cannot be built
(no C compiler) the package installs without it and the force callback runs in Python, with the same numbers.
It is a plain shared library loaded with ctypes (no Python C API), built without fused multiply-adds so that
its arithmetic rounds as Python's does.
"""
import sys

from setuptools import Extension, setup

FLAGS = [] if sys.platform == "win32" else ["-O2", "-ffp-contract=off", "-fno-fast-math"]

# the header declares the structures for both the C code and hotpath.py, which reads it at import: it is package
# data (pyproject.toml) and a dependency of the build
setup(ext_modules=[Extension("slung_mj.model._hotpath", ["slung_mj/model/_hotpath.c"], extra_compile_args=FLAGS,
                             depends=["slung_mj/model/_hotpath_fields.h"],
                             libraries=[] if sys.platform == "win32" else ["pthread"], optional=True)])
