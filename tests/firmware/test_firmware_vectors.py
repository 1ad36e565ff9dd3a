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
    v, omega = gen_vectors.column("cartesian", "v"), gen_vectors.column("cartesian", "omega")
    assert any(r[v] == 0.0 and r[omega] == 0.0 for r in rows)
    assert any(r[omega] != 0.0 for r in rows)


def test_every_column_has_a_name_the_c_tests_read(gen_vectors):
    # each column is defined by name in the header, and the C tests read no row by a number
    text = gen_vectors.HEADER.read_text()
    for table, columns, _ in gen_vectors.SECTIONS:
        for j, name in enumerate(columns):
            assert f"#define DDC_VEC_{table.upper()}_{name.upper()} {j}\n" in text
    bodies = []
    for source in ("test_vectors.c", "test_avoid.c"):
        c = (ROOT / "firmware" / "tests" / source).read_text()
        bodies += re.findall(r"^void test_\w+_vectors\(void\)\n\{.*?^\}", c, re.M | re.S)
    assert len(bodies) == 9  # wrap, odometry, cartesian, wheel PI, posture, path, IR, 2 behaviours
    for body in bodies:
        # a row is read only through DDC_VEC_<TABLE>_<COLUMN> (or a generated fill)
        assert not re.search(r"\br\[(?!DDC_VEC_[A-Z0-9_]+\])", body), body.split("\n", 1)[0]


def test_config_and_state_columns_are_named_by_the_declarations(gen_vectors):
    from diffdrive.behaviours.boundary import BOUNDARY_STATE, BoundaryFollowingConfig
    from diffdrive.behaviours.switching import SWITCHING_STATE, SwitchingConfig
    from diffdrive.law import index_of

    columns = {t: list(c) for t, c, _ in gen_vectors.SECTIONS}
    assert columns["switching_config"] == list(index_of(SwitchingConfig)._fields)
    assert columns["boundary_config"] == list(index_of(BoundaryFollowingConfig)._fields)
    for table, state in (("switching", SWITCHING_STATE), ("boundary", BOUNDARY_STATE)):
        cols = columns[table]
        ins = [c.removesuffix("_in") for c in cols if c.endswith("_in")]
        outs = [c.removesuffix("_out") for c in cols if c.endswith("_out")]
        assert ins == outs == list(state)
    # the generated state fill reads each C field from the column of its declared name
    text = gen_vectors.HEADER.read_text()
    assert "s->start.x = (float)r[DDC_VEC_BOUNDARY_START_X_IN];" in text
    assert "s->turn = (int8_t)r[DDC_VEC_SWITCHING_TURN_IN];" in text


def test_sharp_table_is_current(gen_vectors):
    assert gen_vectors.SHARP_HEADER.read_text() == gen_vectors.render_sharp_table(), (
        "firmware/src/ddc_sharp_table.h is stale: run python tools/gen_vectors.py"
    )
