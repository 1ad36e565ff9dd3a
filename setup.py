"""Build hook: the firmware's C core as the extension ``diffdrive.embedded._ddc``.

Everything else about the package is in ``pyproject.toml``. cffi's ``cffi_modules`` runs
``src/diffdrive/embedded/_build_ffi.py``, which declares the extension from the real headers
in ``firmware/src`` and compiles the core's C files, so ``pip install .`` and
``pip install -e .`` both leave the ``firmware.*`` controllers ready to use.
"""

from setuptools import setup

setup(cffi_modules=["src/diffdrive/embedded/_build_ffi.py:ffibuilder"])
