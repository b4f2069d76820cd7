"""The compiled step loop (bipedga/_loop.c); everything else is declared in pyproject.toml.

The extension is optional: without a C compiler bipedga installs and runs the same evaluations
in Python (episode.evaluate's loop), only slower.
"""

from setuptools import Extension, setup

setup(ext_modules=[Extension("bipedga._loop", ["bipedga/_loop.c"], optional=True,
                             # No fused multiply-add: the loop must round like the Python loop it mirrors.
                             extra_compile_args=["-O2", "-ffp-contract=off", "-fno-fast-math"],
                             libraries=["dl", "m"])])
