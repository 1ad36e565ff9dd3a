"""Finding and checking the firmware library: clear errors naming the fix."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

from diffdrive.embedded import binding as firmware


def test_missing_library_names_the_fix(tmp_path, monkeypatch):
    monkeypatch.setenv(firmware.ENV_VAR, str(tmp_path / "nope.so"))
    with pytest.raises(firmware.FirmwareError, match=r"make -C firmware shared"):
        firmware.load()


def test_not_a_library(tmp_path):
    bogus = tmp_path / "libddc.so"
    bogus.write_text("not an ELF")
    with pytest.raises(firmware.FirmwareError, match=r"cannot load.*make -C firmware shared"):
        firmware.load(bogus)


def _build(tmp_path: Path, source: str) -> Path:
    if shutil.which("gcc") is None:
        pytest.fail("gcc is required for the firmware loader tests", pytrace=False)
    src = tmp_path / "lib.c"
    src.write_text(source)
    out = tmp_path / "libother.so"
    subprocess.run(["gcc", "-shared", "-fPIC", "-o", str(out), str(src)], check=True)
    return out


def test_wrong_library(tmp_path):
    lib = _build(tmp_path, "int something_else(void) { return 1; }\n")
    with pytest.raises(firmware.FirmwareError, match=r"not the diffdrive firmware library"):
        firmware.load(lib)


def test_wrong_version(tmp_path, libddc):
    # the real library's symbols, but an interface version this module does not speak
    src = (Path(__file__).resolve().parents[2] / "firmware" / "src").glob("ddc_*.c")
    out = tmp_path / "libddc_v99.so"
    cmd = ["gcc", "-std=c99", "-shared", "-fPIC", "-DDDC_ABI_VERSION_OVERRIDE=99", "-o", str(out)]
    subprocess.run([*cmd, *map(str, sorted(src)), "-lm"], check=True)
    with pytest.raises(firmware.FirmwareError, match=r"interface version 99.*clean shared"):
        firmware.load(out)


def test_default_path_is_the_build_folder(monkeypatch):
    monkeypatch.delenv(firmware.ENV_VAR, raising=False)
    p = firmware.library_path()
    assert p == firmware.default_library_path()
    assert p.parts[-3:] == ("firmware", "build", "libddc.so")


def test_loaded_library_checks_out(fw):
    lib = fw.load()
    assert lib.ddc_abi_version() == fw.ABI_VERSION
    assert lib.ddc_abi_struct_size(200) == 0
