"""Build the firmware's C core as a Python extension (cffi, API mode), from its real headers.

The declarations handed to ``ffi.cdef`` are not written here: they are read out of
``firmware/src/ddc.h`` and the headers it includes. The C preprocessor expands them (with a
stand-in ``<stdint.h>`` that only names the fixed-width types, so no system header reaches the
parser), pycparser parses the result, and every typedef and function prototype declared in a
``firmware/src`` header is written back out as C; function bodies (the ``static inline``
helpers) become prototypes. The headers' integer ``#define`` constants named ``DDC_*`` are
declared too, their values taken from the compiler (``#define NAME ...``). ``set_source``
then compiles the core's ``ddc_*.c`` files (never the AVR port in ``src/port/``) into the
module ``diffdrive.embedded._ddc``, so a struct or prototype changed in a header reaches Python
with no edit here. The module also records a hash of the sources it was built from, so that the
loader can tell a build that no longer matches the tree in front of it.

Setuptools runs this through ``cffi_modules`` (``setup.py``) whenever the package is installed
(``pip install .`` or ``pip install -e .``). ``python src/diffdrive/embedded/_build_ffi.py``
rebuilds the extension in place (``--if-stale``: only when the sources changed), which is what
``make`` does before the tests.

This file runs as a plain script (setuptools executes it outside the package), so it imports
nothing from ``diffdrive``.
"""

from __future__ import annotations

import argparse
import hashlib
import os
import re
import shlex
import shutil
import subprocess
import sys
import sysconfig
import tempfile
from pathlib import Path

import cffi
from pycparser import c_ast, c_generator, c_parser

__all__ = [
    "MODULE",
    "cdef_source",
    "make_builder",
    "source_files",
    "source_hash",
]

#: The extension's full module name.
MODULE = "diffdrive.embedded._ddc"
#: The firmware's C sources of the source tree this file lives in.
SOURCE_DIR = Path(__file__).resolve().parents[3] / "firmware" / "src"
_UMBRELLA = "ddc.h"
# the fixed-width types the headers use, for the parser only (cffi knows them natively)
_STDINT_STUB = "".join(
    f"typedef {c} {name};\n"
    for name, c in (
        ("int8_t", "signed char"),
        ("uint8_t", "unsigned char"),
        ("int16_t", "short"),
        ("uint16_t", "unsigned short"),
        ("int32_t", "int"),
        ("uint32_t", "unsigned int"),
        ("int64_t", "long long"),
        ("uint64_t", "unsigned long long"),
        ("size_t", "unsigned long"),
    )
)
_INT_LITERAL = re.compile(r"^\(?\s*-?(0[xX][0-9a-fA-F]+|\d+)[uUlL]*\s*\)?$")


class BuildError(RuntimeError):
    """The headers could not be preprocessed or parsed; the message says which and why."""


def source_files(src_dir: Path = SOURCE_DIR) -> list[Path]:
    """The core's headers and C files (``ddc*.h``, ``ddc_*.c``), sorted; the port is left out."""
    files = sorted([*src_dir.glob("ddc*.h"), *src_dir.glob("ddc_*.c")])
    if not files:
        raise BuildError(f"no firmware sources (ddc*.h, ddc_*.c) in {src_dir}")
    return files


def source_hash(src_dir: Path = SOURCE_DIR) -> str:
    """SHA-256 over the names and bytes of :func:`source_files`: what a build was made from."""
    h = hashlib.sha256()
    for path in source_files(src_dir):
        h.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    return h.hexdigest()


def _preprocessor() -> list[str]:
    cc = os.environ.get("CC") or sysconfig.get_config_var("CC") or "cc"
    cmd = shlex.split(cc)
    if shutil.which(cmd[0]) is None:
        raise BuildError(
            f"no C compiler ({cmd[0]!r}) to build the firmware extension: install gcc "
            "(Debian: apt-get install gcc) or set CC"
        )
    return cmd


def _run_cpp(src_dir: Path, stub_dir: Path, extra: list[str]) -> str:
    cmd = [
        *_preprocessor(),
        "-E",
        "-std=c99",
        "-nostdinc",
        "-undef",
        f"-I{stub_dir}",
        f"-I{src_dir}",
        *extra,
        str(src_dir / _UMBRELLA),
    ]
    proc = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        raise BuildError(f"preprocessing {src_dir / _UMBRELLA} failed:\n{proc.stderr}")
    return proc.stdout


def _strip_body(node: c_ast.FuncDef) -> c_ast.Decl:
    decl = node.decl
    decl.storage = [s for s in decl.storage if s != "static"]
    decl.funcspec = [s for s in decl.funcspec if s != "inline"]
    return decl


def cdef_source(src_dir: Path = SOURCE_DIR) -> str:
    """The ``ffi.cdef`` text: everything ``ddc.h`` declares, as the preprocessor sees it.

    Parameters
    ----------
    src_dir : Path
        A folder holding ``ddc.h`` and the headers it includes (the real ``firmware/src``, or a
        modified copy of it).

    Returns
    -------
    str
        Typedefs and function prototypes in header order, then ``#define NAME ...`` for each
        integer ``DDC_*`` constant.

    Raises
    ------
    BuildError
        If the preprocessor or the parser fails.
    """
    src_dir = Path(src_dir).resolve()
    with tempfile.TemporaryDirectory() as tmp:
        stub = Path(tmp)
        (stub / "stdint.h").write_text(_STDINT_STUB)
        text = _run_cpp(src_dir, stub, [])
        macros = _run_cpp(src_dir, stub, ["-dM"])
        try:
            ast = c_parser.CParser().parse(text, str(src_dir / _UMBRELLA))
        except Exception as exc:  # pycparser raises its own ParseError and plain errors
            raise BuildError(f"cannot parse the firmware headers: {exc}") from exc
        gen = c_generator.CGenerator()
        lines: list[str] = []
        for node in ast.ext:
            where = Path(node.coord.file).resolve() if node.coord and node.coord.file else None
            if where is None or where.parent != src_dir:
                continue  # the stand-in stdint.h
            if isinstance(node, c_ast.FuncDef):
                node = _strip_body(node)
            lines.append(gen.visit(node) + ";")
    for line in sorted(macros.splitlines()):
        parts = line.split(None, 2)
        if len(parts) == 3 and parts[0] == "#define" and parts[1].startswith("DDC_"):
            if "(" not in parts[1] and _INT_LITERAL.match(parts[2]):
                lines.append(f"#define {parts[1]} ...")
    return "\n".join(lines) + "\n"


def make_builder(
    src_dir: Path = SOURCE_DIR,
    module: str = MODULE,
    define_macros: list[tuple[str, str | None]] | None = None,
    relative: bool = True,
) -> cffi.FFI:
    """An FFI builder for the core in ``src_dir``, declared from its headers.

    Parameters
    ----------
    src_dir : Path
        The firmware's ``src`` folder.
    module : str
        Full name of the extension module to build.
    define_macros : list of (name, value), optional
        Extra ``-D`` definitions for the compiler (the tests build a mismatched version).
    relative : bool
        Name the sources relative to the working folder where they lie below it (what
        setuptools wants); ``False`` names them by absolute path.

    Returns
    -------
    cffi.FFI
        Ready for ``compile()`` or setuptools' ``cffi_modules``.
    """
    src_dir = Path(src_dir).resolve()
    ffi = cffi.FFI()
    ffi.cdef(cdef_source(src_dir))
    ffi.cdef("const char *ddc_ffi_source_hash(void);")
    digest = source_hash(src_dir)
    preamble = (
        f'#include "{_UMBRELLA}"\n'
        "static const char *ddc_ffi_source_hash(void)\n"
        f'{{\n    return "{digest}";\n}}\n'
    )
    cwd = Path.cwd()

    def rel(p: Path) -> str:
        # setuptools prefers source paths relative to the project (setup.py's folder); a
        # build in a temporary folder (``ffi.compile(tmpdir=...)`` works there) needs them whole
        if not relative:
            return str(p)
        try:
            return str(p.relative_to(cwd))
        except ValueError:
            return str(p)

    ffi.set_source(
        module,
        preamble,
        sources=[rel(p) for p in source_files(src_dir) if p.suffix == ".c"],
        include_dirs=[rel(src_dir)],
        define_macros=list(define_macros or []),
        extra_compile_args=["-O2"],
        libraries=["m"],
    )
    return ffi


def _built_hash(target_dir: Path) -> str | None:
    """The source hash of the extension already in ``target_dir``, or None."""
    if not any(target_dir.glob("_ddc.*")):
        return None
    code = (
        "import importlib.util, sys\n"
        "spec = importlib.util.spec_from_file_location('_ddc', sys.argv[1])\n"
        "m = importlib.util.module_from_spec(spec); spec.loader.exec_module(m)\n"
        "print(m.ffi.string(m.lib.ddc_ffi_source_hash()).decode())\n"
    )
    for path in target_dir.glob("_ddc.*"):
        if path.suffix in (".so", ".pyd"):
            proc = subprocess.run(
                [sys.executable, "-c", code, str(path)], capture_output=True, text=True
            )
            if proc.returncode == 0:
                return proc.stdout.strip()
    return None


def build_in_place(if_stale: bool = False) -> Path | None:
    """Compile the extension next to this file (the package folder of a source checkout).

    Returns the path of the new extension, or None if ``if_stale`` and it was up to date.
    """
    target = Path(__file__).resolve().parent
    if if_stale and _built_hash(target) == source_hash():
        return None
    with tempfile.TemporaryDirectory() as tmp:
        out = make_builder(relative=False).compile(tmpdir=tmp, verbose=False)
        built = Path(out)
        dest = target / built.name
        shutil.copy2(built, dest.with_suffix(".tmp"))
        os.replace(dest.with_suffix(".tmp"), dest)
    return dest


#: What setuptools' ``cffi_modules = [".../_build_ffi.py:ffibuilder"]`` builds (it runs this file
#: under the name ``__cffi__``); None when imported.
ffibuilder: cffi.FFI | None = make_builder() if __name__ == "__cffi__" else None


def main(argv: list[str] | None = None) -> int:
    """Command line: rebuild the extension in place."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--if-stale", action="store_true", help="only when the sources changed")
    args = ap.parse_args(argv)
    try:
        dest = build_in_place(args.if_stale)
    except (BuildError, cffi.VerificationError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    print(f"firmware extension rebuilt: {dest}" if dest else "firmware extension up to date")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
