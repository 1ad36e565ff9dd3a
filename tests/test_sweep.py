"""Parameter sweeps: axis parsing, the grid, the local batch and a Dask LocalCluster."""

from __future__ import annotations

import csv
import sys

import pytest
from PIL import Image

from diffdrive.scenarios import ScenarioError, load_scenario
from diffdrive.scenarios.loader import parse_value
from diffdrive.sim import simulate
from diffdrive.sweep import (
    CSV_RESULT_COLUMNS,
    SweepError,
    _override_text,
    build_grid,
    parse_param,
    run_sweep,
)

# k_s < k_theta throughout (inside the stability region, so no warnings); 20 s is too short
# for k_s = 0.1 to reach (1, 1), long enough for the others: the grid mixes both outcomes
PARAMS = ["controller.k_s=0.1:0.4:4", "controller.k_theta=0.5,1.0"]
SETS = ["simulation.duration=30"]  # k_s = 0.4 arrives (19 s at the top speed), 0.1 not


def _read(path):
    with open(path, newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


# ---- parse_param ---------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("text", "key", "values"),
    [
        ("controller.k_s=0.1:0.7:4", "controller.k_s", (0.1, 0.3, 0.5, 0.7)),
        ("controller.k_s = 0.7:0.1:4", "controller.k_s", (0.7, 0.5, 0.3, 0.1)),
        ("a.b=-1:1:3", "a.b", (-1, 0, 1)),
        ("a.b=-1.0:1:3", "a.b", (-1.0, 0.0, 1.0)),
        ("simulation.seed=0:9:10", "simulation.seed", tuple(range(10))),
        ("simulation.seed=0:1:3", "simulation.seed", (0.0, 0.5, 1.0)),
        ("controller.k_s=0.1,0.3,0.5", "controller.k_s", (0.1, 0.3, 0.5)),
        ("controller.k_s=0.1, 1e-3", "controller.k_s", (0.1, 0.001)),
        ("controller.k_s=0.25", "controller.k_s", (0.25,)),
        ("simulation.integrator=euler,rk4", "simulation.integrator", ("euler", "rk4")),
        ("simulation.stop_at_goal=true,false", "simulation.stop_at_goal", (True, False)),
    ],
)
def test_parse_param(text, key, values):
    got_key, got = parse_param(text)
    assert got_key == key
    assert got == pytest.approx(values, abs=1e-15)
    assert [type(v) for v in got] == [type(v) for v in values]


def test_parse_param_range_is_linspace():
    import numpy as np

    _, values = parse_param("k=0.1:0.7:7")
    assert list(values) == np.linspace(0.1, 0.7, 7).tolist()


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("controller.k_s", "expected key.path"),
        ("=0.1:0.7:4", "bad key path"),
        ("controller..k_s=1", "bad key path"),
        ("controller.k_s=", "no values"),
        ("controller.k_s=0.1:0.7", "three fields"),
        ("controller.k_s=0.1:0.7:4:5", "three fields"),
        ("controller.k_s=0.1:0.7:x", "whole number"),
        ("controller.k_s=0.1:0.7:2.5", "whole number"),
        ("controller.k_s=0.1:0.7:1", "at least 2"),
        ("controller.k_s=0.3:0.3:4", "equal"),
        ("controller.k_s=a:0.7:4", "must be numbers"),
        ("controller.k_s=0.1:nan:4", "finite"),
        ("controller.k_s=0.1,,0.3", "empty item"),
        ("controller.k_s=0.1,inf", "finite"),
        ("controller.k_s=0.1,0.1", "appears twice"),
        ("controller.k_s=[1, 2]", "not a number"),
    ],
)
def test_parse_param_errors(text, match):
    with pytest.raises(SweepError, match=match) as info:
        parse_param(text)
    assert "controller.k_s=0.1:0.7:4" in str(info.value)  # every message shows the syntax


def test_errors_are_scenario_errors():
    assert issubclass(SweepError, ScenarioError)  # the CLI prints those as one line


@pytest.mark.parametrize("value", [1e-05, 2.5e20, 0.1, -3.0, 7, True, "rk4"])
def test_override_text_reads_back_unchanged(value):
    back = parse_value(_override_text(value))
    assert back == value
    assert type(back) is type(value)


# ---- the grid ---------------------------------------------------------------------------
def test_grid_is_the_product_in_order():
    axes, points = build_grid("go-to-point", PARAMS, SETS)
    assert [k for k, _ in axes] == ["controller.k_s", "controller.k_theta"]
    assert len(points) == 8
    assert points[0] == ["simulation.duration=30", "controller.k_s=0.1", "controller.k_theta=0.5"]
    assert points[1][-1] == "controller.k_theta=1.0"
    assert points[-1][1] == "controller.k_s=0.4"


def test_grid_adds_the_file_sweep_axes():
    # thesis/fig4.16 sweeps controller.k_s itself; it becomes a second axis
    axes, points = build_grid("thesis/fig4.16", ["controller.k_theta=1.0,1.5"])
    assert axes[0] == ("controller.k_theta", (1.0, 1.5))
    assert axes[1] == ("controller.k_s", (0.1, 0.3, 0.5, 0.7))
    assert len(points) == 8
    # a param on the swept key replaces the file's values
    axes, _ = build_grid("thesis/fig4.16", ["controller.k_s=0.2,0.4"])
    assert axes == [("controller.k_s", (0.2, 0.4))]
    # and so does a fixed override
    with pytest.raises(SweepError, match="nothing to sweep"):
        build_grid("thesis/fig4.16", [], ["controller.k_s=0.3"])


def test_grid_errors():
    with pytest.raises(SweepError, match="given twice"):
        build_grid("go-to-point", ["controller.k_s=0.1,0.2", "controller.k_s=0.3,0.4"])
    with pytest.raises(SweepError, match="both swept"):
        build_grid("go-to-point", ["controller.k_s=0.1,0.2"], ["controller.k_s=0.3"])
    with pytest.raises(SweepError, match="nothing to sweep"):
        build_grid("go-to-point", [])
    with pytest.raises(ScenarioError, match="neither a scenario file"):
        build_grid("no-such-scenario", PARAMS)


def test_bad_key_fails_before_running(tmp_path):
    with pytest.raises(ScenarioError, match="k_z"):
        run_sweep("go-to-point", ["controller.k_z=0.1,0.2"], tmp_path)
    assert not (tmp_path / "sweep.csv").exists()


# ---- local runs ---------------------------------------------------------------------------
@pytest.fixture(scope="module")
def local_csv(tmp_path_factory):
    out = tmp_path_factory.mktemp("local")
    calls = []
    path = run_sweep(
        "go-to-point", PARAMS, out, overrides=SETS, progress=lambda d, n: calls.append((d, n))
    )
    return path, calls


def test_local_sweep_matches_single_runs(local_csv):
    path, _ = local_csv
    assert path.name == "sweep.csv"
    rows = _read(path)
    assert list(rows[0]) == ["controller.k_s", "controller.k_theta", *CSV_RESULT_COLUMNS]
    assert len(rows) == 8
    statuses = set()
    for row in rows:
        ks, kt = row["controller.k_s"], row["controller.k_theta"]
        sc = load_scenario(
            "go-to-point", [*SETS, f"controller.k_s={ks}", f"controller.k_theta={kt}"]
        )
        traj = simulate(sc)
        assert row["reached_goal"] == ("true" if traj.reached_goal else "false")
        assert float(row["final_distance"]) == traj.final_distance  # exact: repr round-trips
        assert float(row["path_length"]) == traj.path_length
        if traj.time_to_goal is None:
            assert row["time_to_goal"] == ""
        else:
            assert float(row["time_to_goal"]) == traj.time_to_goal
        assert row["collided"] == ("true" if traj.collided else "false")
        assert row["status"] == traj.status
        statuses.add(traj.status)
    assert statuses == {"goal", "timeout"}  # the grid holds both outcomes


def test_local_sweep_progress_and_figure(local_csv):
    path, calls = local_csv
    assert calls == [(0, 8), (8, 8)]
    with Image.open(path.with_name("sweep.png")) as im:
        assert im.format == "PNG"
        assert im.size[0] > 300


def test_local_chunks_give_the_same_csv(local_csv, tmp_path):
    path, _ = local_csv
    calls = []
    again = run_sweep(
        "go-to-point",
        PARAMS,
        tmp_path,
        overrides=SETS,
        chunk_size=3,
        progress=lambda d, n: calls.append((d, n)),
    )
    assert again.read_bytes() == path.read_bytes()
    assert calls == [(0, 8), (3, 8), (6, 8), (8, 8)]


def test_sweep_over_steps_runs_each_batch_apart(tmp_path):
    # runs of different durations cannot share a batch; each still equals its single run
    path = run_sweep(
        "go-to-point", ["simulation.duration=5,15", "controller.k_s=0.3,0.4"], tmp_path
    )
    rows = _read(path)
    assert [r["simulation.duration"] for r in rows] == ["5", "5", "15", "15"]
    for row in rows:
        sc = load_scenario(
            "go-to-point",
            [
                f"simulation.duration={row['simulation.duration']}",
                f"controller.k_s={row['controller.k_s']}",
            ],
        )
        assert float(row["final_distance"]) == simulate(sc).final_distance


@pytest.mark.parametrize(
    "params",
    [
        ["controller.k_s=0.2:0.4:3"],
        ["controller.k_s=0.2,0.4", "controller.k_theta=0.5,1.0", "simulation.duration=5,10"],
    ],
)
def test_one_and_three_axes_write_a_figure(tmp_path, params):
    path = run_sweep("go-to-point", params, tmp_path)
    with Image.open(path.with_name("sweep.png")) as im:
        assert im.format == "PNG"
    n = 1
    for p in params:
        n *= len(parse_param(p)[1])
    assert len(_read(path)) == n


def test_bad_chunk_size(tmp_path):
    with pytest.raises(SweepError, match="chunk_size"):
        run_sweep("go-to-point", PARAMS, tmp_path, chunk_size=0)


# ---- Dask ---------------------------------------------------------------------------------
def test_without_dask_the_error_names_the_extra(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed fails
    with pytest.raises(SweepError, match=r'pip install "diffdrive\[dask\]"'):
        run_sweep("go-to-point", PARAMS, tmp_path, overrides=SETS, scheduler="tcp://127.0.0.1:1")
    assert not (tmp_path / "sweep.csv").exists()


def test_scheduler_of_the_wrong_type(tmp_path):
    pytest.importorskip("distributed")
    with pytest.raises(SweepError, match="scheduler must be"):
        run_sweep("go-to-point", PARAMS, tmp_path, overrides=SETS, scheduler=42)


def test_local_cluster_gives_the_same_csv(local_csv, tmp_path):
    distributed = pytest.importorskip("distributed")
    path, _ = local_csv
    calls = []
    with (
        distributed.LocalCluster(
            n_workers=1, threads_per_worker=1, processes=False, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        by_client = run_sweep(
            "go-to-point",
            PARAMS,
            tmp_path / "client",
            overrides=SETS,
            scheduler=client,
            chunk_size=3,
            progress=lambda d, n: calls.append((d, n)),
        )
        by_address = run_sweep(
            "go-to-point",
            PARAMS,
            tmp_path / "address",
            overrides=SETS,
            scheduler=cluster.scheduler_address,
        )
    assert by_client.read_bytes() == path.read_bytes()
    assert by_address.read_bytes() == path.read_bytes()
    # three chunks of 3, 3 and 2 points, finished in any order
    assert calls[0] == (0, 8)
    assert calls[-1] == (8, 8)
    assert len(calls) == 4
    assert [d for d, _ in calls] == sorted(d for d, _ in calls)
