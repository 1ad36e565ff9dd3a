"""Finding and checking the firmware extension: clear errors naming the fix."""

from __future__ import annotations

import importlib.util
import shutil
import sys
from pathlib import Path

import pytest

from diffdrive.embedded import _build_ffi
from diffdrive.embedded import binding as firmware

SRC = Path(__file__).resolve().parents[2] / "firmware" / "src"


def test_missing_extension_names_the_fix(no_extension):
    with pytest.raises(firmware.FirmwareError, match=r"_ddc_not_built is not built.*pip install"):
        firmware.load()


def test_not_the_extension():
    with pytest.raises(firmware.FirmwareError, match=r"json is not the diffdrive firmware"):
        firmware.load("json")


def _compile(tmp_path: Path, monkeypatch, name: str, src: Path, macros=None) -> str:
    """Compile an extension variant into tmp_path and make it importable as ``name``."""
    if shutil.which("gcc") is None and shutil.which("cc") is None:
        pytest.fail("a C compiler is required for the firmware loader tests", pytrace=False)
    monkeypatch.chdir(tmp_path)
    out = _build_ffi.make_builder(src, name, macros).compile(tmpdir=str(tmp_path), verbose=False)
    assert Path(out).is_file()
    monkeypatch.syspath_prepend(str(tmp_path))
    importlib.invalidate_caches()
    return name


def test_wrong_version(tmp_path, monkeypatch):
    # the real core, but an interface version this module does not speak
    name = _compile(tmp_path, monkeypatch, "_ddc_v99", SRC, [("DDC_ABI_VERSION_OVERRIDE", "99")])
    with pytest.raises(firmware.FirmwareError, match=r"interface version 99.*make ffi"):
        firmware.load(name)


def test_a_variant_built_from_the_same_headers_checks_out(tmp_path, monkeypatch):
    name = _compile(tmp_path, monkeypatch, "_ddc_same", SRC)
    core = firmware.load(name)
    assert core.lib.ddc_abi_version() == firmware.ABI_VERSION
    # the hash the variant carries is that of the sources it was built from
    assert core.ffi.string(core.lib.ddc_ffi_source_hash()).decode() == _build_ffi.source_hash(SRC)


def test_a_stale_build_is_refused_naming_the_fix(tmp_path, monkeypatch, fw):
    # the checkout's sources change after the build: the loader must not run the old code
    copy = tmp_path / "src"
    shutil.copytree(SRC, copy)
    with (copy / "ddc_cartesian.c").open("a") as f:
        f.write("\n/* edited */\n")
    monkeypatch.setattr(firmware, "source_dir", lambda: copy)
    firmware._load.cache_clear()
    try:
        with pytest.raises(firmware.FirmwareError, match=r"other firmware sources.*make ffi"):
            firmware.load()
    finally:
        firmware._load.cache_clear()


def test_the_installed_extension_is_current_and_checks_out(fw):
    core = fw.load()
    assert core.module == "diffdrive.embedded._ddc"
    assert core.lib.ddc_abi_version() == fw.ABI_VERSION == 2
    assert core.ffi.string(core.lib.ddc_ffi_source_hash()).decode() == _build_ffi.source_hash()


def test_source_dir_is_the_checkout_s_firmware():
    assert firmware.source_dir() == SRC


def test_source_hash_sees_every_core_file_and_only_those(tmp_path):
    copy = tmp_path / "src"
    shutil.copytree(SRC, copy)
    before = _build_ffi.source_hash(copy)
    (copy / "port" / "ddc_port.h").write_text("/* the AVR port is not part of the host build */\n")
    assert _build_ffi.source_hash(copy) == before
    (copy / "ddc_types.h").write_text((copy / "ddc_types.h").read_text() + "\n")
    assert _build_ffi.source_hash(copy) != before


def test_the_declarations_come_from_the_headers():
    text = _build_ffi.cdef_source(SRC)
    # a prototype, a typedef'd struct, a static inline helper (as a prototype), a constant
    assert "uint8_t ddc_cartesian_step(const ddc_cartesian_config_t *config," in text
    assert "} ddc_boundary_config_t;" in text
    assert "int16_t ddc_round_pwm(float value);" in text
    assert "#define DDC_BOUNDARY_CW ..." in text
    # nothing of the stand-in <stdint.h>, no function body, no port
    assert "typedef unsigned char uint8_t" not in text
    assert "return" not in text
    assert "ddc_port" not in text


def test_a_header_that_does_not_parse_is_a_clear_build_error(tmp_path):
    copy = tmp_path / "src"
    shutil.copytree(SRC, copy)
    (copy / "ddc_limiter.h").write_text("typedef struct { float x } broken_t;\n")
    with pytest.raises(_build_ffi.BuildError, match=r"cannot parse the firmware headers"):
        _build_ffi.cdef_source(copy)


def test_build_script_runs_as_setuptools_runs_it(monkeypatch):
    # cffi_modules executes the file under the name __cffi__ and takes `ffibuilder`
    monkeypatch.chdir(SRC.parents[1])
    spec = importlib.util.spec_from_file_location("__cffi__", _build_ffi.__file__)
    assert spec is not None
    assert spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules.pop("__cffi__", None)
    spec.loader.exec_module(module)
    assert module.ffibuilder is not None
    assert module.MODULE == "diffdrive.embedded._ddc"
