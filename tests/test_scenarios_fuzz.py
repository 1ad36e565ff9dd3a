"""Property-based fuzzing of the scenario loader and ``diffdrive check``.

Generated inputs sit around the valid schema: YAML documents whose keys are mostly the
schema's own (so generation reaches deep into the loader) with values drawn from numbers of
every size, numeric text, control characters, lists and mappings; the same documents with
aliases or odd tags spliced in; and byte strings mutated from a valid file. For every input:
``check`` exits 0 or 2 (never 1), prints no traceback, finishes quickly, and the loader API
raises nothing but its documented errors, within a bounded amount of memory. The slower,
coverage-guided run is ``make fuzz`` (``tests/fuzz/``).
"""

from __future__ import annotations

import contextlib
import io
import time
import tracemalloc
import warnings
from pathlib import Path

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from diffdrive.cli import main
from diffdrive.params import ParameterError
from diffdrive.scenarios import ScenarioError, load_scenarios

VALID = (Path(__file__).parent / "fuzz" / "corpus" / "valid-go-to-point.yaml").read_bytes()

SCHEMA_KEYS = [
    "name", "description", "robot", "start", "goal", "controller", "simulation", "obstacles",
    "bounds", "sensors", "sweep", "type", "k_s", "k_theta", "v_max", "wheel_radius",
    "wheel_separation", "ticks_per_rev", "encoder", "model", "motor", "wheel_loop", "kp", "ki",
    "dt", "duration", "record_dt", "control_period", "seed", "faults", "slip", "count", "sensor",
    "segment", "circle", "center", "radius", "polygon", "polyline", "cartesian", "ring",
    "nearest", "ultrasonic", "waypoints", "stop_at_goal", "controller.k_s",
]  # fmt: skip

numbers = st.one_of(
    st.integers(min_value=-(10**30), max_value=10**30),
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0, 1, -1, 0.001, 0.4, 0.5, 1e-3, 1e9, 1e10, 1e308, 2**53, 2**63, 10**8]),
)
text = st.one_of(
    st.sampled_from([*SCHEMA_KEYS, "0", "1e-3", " 0.5 ", "..", "../x", "a\nb", "\x00", ""]),
    st.text(max_size=12),
)
leaves = st.one_of(numbers, text, st.booleans(), st.none())
values = st.recursive(
    leaves,
    lambda inner: st.one_of(
        st.lists(inner, max_size=5),
        st.dictionaries(st.sampled_from(SCHEMA_KEYS), inner, max_size=5),
    ),
    max_leaves=25,
)
documents = st.dictionaries(
    st.one_of(st.sampled_from(SCHEMA_KEYS[:11]), text), values, min_size=1, max_size=8
)
controllers = st.fixed_dictionaries(
    {"type": st.sampled_from(["cartesian", "posture", "astolfi", "cruise", "switching", "x"])},
    optional={"k_s": numbers, "k_theta": numbers, "v_max": numbers},
)


def _dump(doc: object) -> str:
    return yaml.safe_dump(doc, default_flow_style=True, allow_unicode=True, width=10**6)


splices = st.sampled_from(
    [
        "a: &a [1, 2]\nb: *a\n",
        "a: &a {k: 1}\nb: {<<: *a}\n",
        "x: !!binary aGk=\n",
        "x: !!python/object/apply:os.system [true]\n",
        "x: !!timestamp 2001-12-14\n",
        "x: [" * 40 + "]" * 40 + "\n",
        "x: {? [1]: 2}\n",
        "--- 1\n--- 2\n",
        "\t\x00\x1b[31m\n",
        "\ufeffname: x\n",
    ]
)


@st.composite
def mutated_bytes(draw: st.DrawFn) -> bytes:
    data = bytearray(VALID)
    for _ in range(draw(st.integers(1, 6))):
        at = draw(st.integers(0, len(data)))
        op = draw(st.sampled_from(["insert", "delete", "replace"]))
        chunk = draw(st.binary(min_size=1, max_size=8))
        if op == "insert":
            data[at:at] = chunk
        elif op == "delete":
            del data[at : at + len(chunk)]
        else:
            data[at : at + len(chunk)] = chunk
    return bytes(data)


inputs = st.one_of(
    documents.map(_dump).map(str.encode),
    st.tuples(documents, controllers).map(
        lambda dc: _dump({**dc[0], "controller": dc[1]}).encode()
    ),
    st.tuples(documents.map(_dump), splices).map(lambda ds: (ds[1] + ds[0]).encode()),
    mutated_bytes(),
    st.binary(max_size=200),
)

FUZZ = settings(
    max_examples=120,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)


def _check(path: Path) -> tuple[int, str]:
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = main(["check", str(path)])
    return code, err.getvalue()


@FUZZ
@given(data=inputs)
def test_check_exits_0_or_2_with_one_line_and_no_traceback(tmp_path_factory, data):
    path = tmp_path_factory.mktemp("fuzz") / "s.yaml"
    path.write_bytes(data)
    t0 = time.perf_counter()
    code, err = _check(path)
    assert time.perf_counter() - t0 < 5.0  # bounded: no expansion, no hang
    assert code in (0, 2), err
    assert "Traceback" not in err
    # every line is the command's own (an error or a warning): no value spills a newline
    assert all(line.startswith("diffdrive: ") for line in err.splitlines()), err
    if code == 2:
        errors = [line for line in err.splitlines() if line.startswith("diffdrive: error:")]
        assert len(errors) == 1, err
        assert len(errors[0]) < 1000  # never the offending value whole


@FUZZ
@given(data=inputs)
def test_the_loader_raises_only_its_own_errors_in_bounded_memory(tmp_path_factory, data):
    path = tmp_path_factory.mktemp("fuzz") / "s.yaml"
    path.write_bytes(data)
    message = ""
    tracemalloc.start()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # gains outside a stability region only warn
            load_scenarios(str(path))
    except (ScenarioError, ParameterError) as exc:
        message = str(exc)
    finally:
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
    assert "\n" not in message
    assert peak < 64 * 2**20  # a file of at most 200 kB costs well under 64 MB to judge


CORPUS = sorted((Path(__file__).parent / "fuzz" / "corpus").glob("*.yaml"))


def test_the_fuzz_corpus_replays_valid_seeds_ok_and_hostile_ones_refused():
    assert len(CORPUS) >= 10
    for path in CORPUS:
        code, err = _check(path)
        expected = 0 if path.name.startswith("valid-") else 2
        assert code == expected, (path.name, err)
        assert "Traceback" not in err
