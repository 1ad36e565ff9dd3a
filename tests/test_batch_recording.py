"""Recorded batches: in chunks of robots, refused before the start when too big, streamed.

Each result of a recorded batch must equal ``simulate()`` of its scenario bit for bit (the
simulator's promise), whatever the chunking, and equal again when it is streamed to an
``.npz`` file and read back; a trajectory must own its arrays, so that it keeps no chunk's
record (or another run's) alive.
"""

from __future__ import annotations

import dataclasses
import importlib
import zipfile

import numpy as np
import pytest

from diffdrive.params import ParameterError
from diffdrive.scenarios.loader import load_scenario
from diffdrive.sim import simulate, simulate_batch
from diffdrive.sim.stream import BatchRecording, load_batch

# the module (the package's name ``simulate`` is the function)
S = importlib.import_module("diffdrive.sim.simulate")


def _batch(name: str, n: int, duration: float) -> list:
    sc = load_scenario(name, [f"simulation.duration={duration}"])
    return [
        sc.replace(start=(sc.start[0], sc.start[1], sc.start[2] + 0.05 * i)).replace(
            sim=dataclasses.replace(sc.sim, seed=sc.sim.seed + i)
        )
        for i in range(n)
    ]


@pytest.mark.parametrize(
    ("name", "duration"),
    [("go-to-point", 3.0), ("worlds/clutter", 3.0), ("estimation/figure-eight-ekf", 2.0)],
)
def test_chunks_and_stream_give_what_simulate_gives(
    name, duration, monkeypatch, tmp_path, same_trajectory
):
    scs = _batch(name, 12, duration)
    # a chunk's record of 1 byte: every chunk holds the fewest robots a chunk may (8 or
    # 4 per thread), so 12 robots run in at least two chunks
    monkeypatch.setattr(S, "RECORD_CHUNK_BYTES", 1)
    mem = simulate_batch(scs)
    disk = simulate_batch(scs, stream=tmp_path / "runs.npz")
    assert isinstance(disk, BatchRecording)
    assert len(disk) == 12
    for sc, a, b in zip(scs, mem, disk, strict=True):
        one = simulate(sc)
        same_trajectory(one, a)
        same_trajectory(one, b)
    same_trajectory(disk[-1], mem[11])
    assert [t.final_pose for t in disk[2:5]] == [t.final_pose for t in mem[2:5]]
    disk.close()


def test_a_trajectory_owns_its_arrays():
    # a view (even an empty one, such as the ranges of a robot without sensors) would keep
    # the whole chunk's record alive as long as the trajectory lives
    for traj in [
        *simulate_batch(_batch("go-to-point", 10, 1.0)),
        simulate(_batch("go-to-point", 1, 1.0)[0]),
    ]:
        for f in dataclasses.fields(traj):
            a = getattr(traj, f.name)
            if isinstance(a, np.ndarray):
                assert a.base is None, f.name
                assert not a.flags.writeable, f.name


def test_a_batch_too_big_for_memory_is_refused_before_it_starts(monkeypatch, tmp_path):
    scs = _batch("go-to-point", 20, 10.0)
    # 20 runs of 10 s at the default 10 ms record: 1,002 rows of 14 float64 columns each,
    # about 112 kB a run: 2.2 MB in all, more than the 1 MB said to be available
    monkeypatch.setattr(S, "available_memory", lambda: 1_000_000)
    ran = []
    monkeypatch.setattr(S, "_run_batch", lambda *a: ran.append(a) or [])
    with pytest.raises(ParameterError, match=r"stream it to disk.*stream='runs.npz'"):
        simulate_batch(scs)
    assert ran == []
    # streaming needs one chunk in memory only, and unrecorded runs nothing: both start
    simulate_batch(scs, stream=tmp_path / "runs.npz")
    simulate_batch(scs, record=False)
    assert len(ran) == 2


def test_bad_stream_targets_and_files_get_clear_errors(tmp_path):
    scs = _batch("go-to-point", 2, 0.5)
    with pytest.raises(ParameterError, match=r"must end in \.npz"):
        simulate_batch(scs, stream=tmp_path / "runs.csv")
    (tmp_path / "d.npz").mkdir()
    with pytest.raises(ParameterError, match="is a directory"):
        simulate_batch(scs, stream=tmp_path / "d.npz")
    with pytest.raises(ParameterError, match="drop record=False"):
        simulate_batch(scs, record=False, stream=tmp_path / "r.npz")
    with pytest.raises(ParameterError, match="no such file"):
        load_batch(tmp_path / "missing.npz")
    np.savez(tmp_path / "other.npz", a=np.zeros(3))
    with pytest.raises(ParameterError, match="not a streamed batch"):
        load_batch(tmp_path / "other.npz")
    (tmp_path / "junk.npz").write_bytes(b"not a zip")
    with pytest.raises(ParameterError, match="not a streamed batch"):
        load_batch(tmp_path / "junk.npz")


def test_a_failed_stream_leaves_no_file_and_an_old_one_untouched(monkeypatch, tmp_path):
    target = tmp_path / "runs.npz"
    scs = _batch("go-to-point", 20, 0.5)
    simulate_batch(scs[:3], stream=target)
    before = target.read_bytes()
    calls = []

    def fail_second(*args):
        calls.append(1)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return real(*args)

    real = S._run_batch
    monkeypatch.setattr(S, "RECORD_CHUNK_BYTES", 1)
    monkeypatch.setattr(S, "_run_batch", fail_second)
    with pytest.raises(KeyboardInterrupt):
        simulate_batch(scs, stream=target)
    assert target.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["runs.npz"]
    with zipfile.ZipFile(target) as z:
        assert "index.npy" in z.namelist()
    assert len(load_batch(target)) == 3


@pytest.mark.parametrize("name", ["go-to-point", "worlds/clutter", "estimation/figure-eight-ekf"])
def test_unrecorded_batch_gives_what_unrecorded_simulate_gives(name, same_trajectory):
    scs = _batch(name, 10, 2.0)
    batch = simulate_batch(scs, record=False)
    for sc, traj in zip(scs, batch, strict=True):
        same_trajectory(simulate(sc, record=False), traj)
        # two rows: the start at rest (t = 0, both poses the start, no command, no speed)
        # and the final state
        assert traj.time.tolist() == [0.0, pytest.approx(2.0)]
        assert traj.pose[0].tolist() == list(sc.start)
        assert traj.pose_odom[0].tolist() == list(sc.start)
        assert not traj.command[0].any()
        assert not traj.wheel_speed[0].any()
        assert traj.pose[1].tolist() == list(traj.final_pose)
        for f in dataclasses.fields(traj):
            a = getattr(traj, f.name)
            if isinstance(a, np.ndarray):
                assert not a.flags.writeable, f.name
