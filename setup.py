"""The compiled step loop (bipedga/_loop.c); everything else is declared in pyproject.toml.

The extension is required: it is every episode's step loop (there is no Python fallback, so an
install without a C compiler fails here rather than later).
"""

from setuptools import Extension, setup

setup(ext_modules=[Extension("bipedga._loop", ["bipedga/_loop.c"], optional=False,
                             # No fused multiply-add: the loop must round like the Python loop it mirrors.
                             extra_compile_args=["-O2", "-ffp-contract=off", "-fno-fast-math"],
                             libraries=["dl", "m"])])
