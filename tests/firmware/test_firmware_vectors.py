"""The committed golden vectors equal what tools/gen_vectors.py produces now."""

from __future__ import annotations

import importlib.util
import re
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
NUMBER = re.compile(r"-?INFINITY|-?\d+\.\d*(?:e[-+]?\d+)?|-?\d+e[-+]?\d+")


@pytest.fixture(scope="module")
def gen_vectors():
    spec = importlib.util.spec_from_file_location("gen_vectors", ROOT / "tools" / "gen_vectors.py")
    assert spec is not None
    assert spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["gen_vectors"] = module
    spec.loader.exec_module(module)
    return module


def _split(text: str) -> tuple[str, list[float]]:
    numbers = [float(m.replace("INFINITY", "inf")) for m in NUMBER.findall(text)]
    return NUMBER.sub("#", text), numbers


def test_committed_vectors_are_current(gen_vectors):
    committed = gen_vectors.HEADER.read_text()
    fresh = gen_vectors.render()
    c_shape, c_num = _split(committed)
    f_shape, f_num = _split(fresh)
    assert c_shape == f_shape, "vector layout changed: run python tools/gen_vectors.py"
    assert len(c_num) == len(f_num)
    # identical up to last-bit libm differences between machines
    bad = [
        (i, a, b)
        for i, (a, b) in enumerate(zip(c_num, f_num, strict=True))
        if not (a == b or abs(a - b) <= 1e-12 * max(1.0, abs(b)))
    ]
    assert not bad, f"stale vectors (first: {bad[:3]}): run python tools/gen_vectors.py"


def test_vectors_cover_every_branch(gen_vectors):
    text = gen_vectors.HEADER.read_text()
    for name in ("WRAP", "ODOMETRY", "CARTESIAN"):
        n = int(re.search(rf"#define DDC_VEC_{name}_N (\d+)", text).group(1))
        assert n >= 200, name
    # stop, singular and driving cases all present among the cartesian rows
    rows = gen_vectors.cartesian_rows(__import__("numpy").random.default_rng(gen_vectors.SEED))
    assert any(r[-2] == 0.0 and r[-1] == 0.0 for r in rows)
    assert any(r[-1] != 0.0 for r in rows)


def test_sharp_table_is_current(gen_vectors):
    assert gen_vectors.SHARP_HEADER.read_text() == gen_vectors.render_sharp_table(), (
        "firmware/src/ddc_sharp_table.h is stale: run python tools/gen_vectors.py"
    )
