"""Build hook: the firmware's C core as the extension ``diffdrive.embedded._ddc``.

Everything else about the package is in ``pyproject.toml``. cffi's ``cffi_modules`` runs
``src/diffdrive/embedded/_build_ffi.py``, which declares the extension from the real headers
in ``firmware/src`` and compiles the core's C files, so ``pip install .`` and
``pip install -e .`` both leave the ``firmware.*`` controllers ready to use.

A built (non-editable) package also carries the firmware's and the HIL harness's sources as
``diffdrive/_native/{firmware,hil}``: an installed ``diffdrive hil`` builds its AVR programs
and harness from them, once, into a cache folder (``diffdrive.embedded.hil``).
"""

import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

#: What hardware in the loop needs of the source tree (relative to it), as glob patterns.
NATIVE_FILES = (
    "firmware/Makefile",
    "firmware/src/**/*.c",
    "firmware/src/**/*.h",
    "firmware/examples/*/*.ino",
    "hil/Makefile",
    "hil/hil.c",
    "hil/hil.h",
    "hil/hil_selftest.c",
)


class BuildPyWithNative(build_py):
    """``build_py`` that also copies :data:`NATIVE_FILES` into ``diffdrive/_native``."""

    def run(self) -> None:
        super().run()
        if getattr(self, "editable_mode", False):  # the checkout itself is the source tree
            return
        here = Path(__file__).resolve().parent
        target = Path(self.build_lib) / "diffdrive" / "_native"
        found = 0
        for pattern in NATIVE_FILES:
            for path in sorted(here.glob(pattern)):
                dest = target / path.relative_to(here)
                dest.parent.mkdir(parents=True, exist_ok=True)
                shutil.copyfile(path, dest)
                found += 1
        if not (target / "hil" / "hil.c").is_file() or not (target / "firmware/examples").is_dir():
            raise SystemExit("setup.py: the firmware or HIL sources are missing (see MANIFEST.in)")
        print(f"copied {found} firmware and harness sources into {target}")


setup(
    cffi_modules=["src/diffdrive/embedded/_build_ffi.py:ffibuilder"],
    cmdclass={"build_py": BuildPyWithNative},
)
