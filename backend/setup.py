"""The compiled part of the package (everything else is declared in pyproject.toml): LSODA stepped
from C (``bondstudio/solving/clsoda``: scipy's own lsoda.c and a driver loop), a plain shared
library that ``bondstudio.solving.clsoda`` loads with ctypes. Optional: where no C compiler is
found the package installs without it and LSODA steps through scipy's Python binding, as before."""

from setuptools import Extension, setup

FOLDER = "bondstudio/solving/clsoda"

setup(
    ext_modules=[
        Extension(
            "bondstudio.solving.clsoda._library",
            sources=[f"{FOLDER}/driver.c", f"{FOLDER}/lsoda.c"],
            depends=[f"{FOLDER}/lsoda.h", f"{FOLDER}/blaslapack_declarations.h"],
            include_dirs=[FOLDER],
            extra_compile_args=["-O2", "-std=gnu11"],
            optional=True,
        )
    ]
)
