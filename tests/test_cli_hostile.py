"""The command line against scenario files from strangers.

No hostile name places a file outside the output folder; ``check`` and ``run`` agree on what
they accept and on its memory; Ctrl-C ends a long run (single or batch) within half a second
with exit 130 and one line, leaving nothing half-written.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path
from typing import ClassVar

import pytest

from diffdrive.cli import main
from diffdrive.sim.budget import BASE_BYTES, recording_budget

QUICK = "controller: {type: cartesian, k_s: 0.4, k_theta: 0.5}\nsimulation: {duration: 0.5}\n"

HOSTILE_NAMES = [
    "../../ESCAPED",
    "../../../../../../../../tmp/ESCAPED_ROOT",
    "/tmp/ABSOLUTE_NAME",
    "..",
    "a/../../b",
    "sub/dir/name",
    "~/home_name",
    "C:\\\\evil",
    "[bold]x[/bold] [link=file:///etc]y",
    "x" * 190,
]


def _files(root: Path) -> set[Path]:
    return {p for p in root.rglob("*") if p.is_file()}


@pytest.mark.parametrize("name", HOSTILE_NAMES)
def test_no_name_places_a_file_outside_the_output_folder(tmp_path, monkeypatch, name):
    work = tmp_path / "w" / "a" / "b"
    work.mkdir(parents=True)
    scen = tmp_path / "w" / "hostile.yaml"
    scen.write_text(f"name: {json.dumps(name)}\n" + QUICK)
    monkeypatch.chdir(work)
    before = _files(tmp_path)
    given = tmp_path / "given"
    commands = [
        ["run", str(scen), "--quiet"],  # default out/<name>/
        ["run", str(scen), "--quiet", "--no-plot", "--out", str(given / "run")],
        ["animate", str(scen), "--quiet", "--max-frames", "2"],
        ["sweep", str(scen), "--quiet", "--param", "controller.k_s=0.2,0.3"],
        ["check", str(scen), "--out", str(given / "check.txt")],
    ]
    for argv in commands:
        # 0.5 s does not reach the goal: `run` says so with the timeout code, 3
        assert main(argv) == (3 if argv[0] == "run" else 0), argv
    new = _files(tmp_path) - before
    assert new  # something was written...
    for path in new:  # ... and all of it inside out/ (the default) or the given --out
        assert path.is_relative_to(work / "out") or path.is_relative_to(given), path
    assert not Path("/tmp/ESCAPED_ROOT").exists()
    assert not Path("/tmp/ABSOLUTE_NAME").exists()
    # one folder directly under out/ per default-named command (run, animate, sweep)
    for child in (work / "out").iterdir():
        assert child.is_dir()
        assert not child.name.startswith(".")


def test_bad_out_is_refused_before_any_work(tmp_path, capsys):
    existing = tmp_path / "file"
    existing.write_text("keep me\n")
    assert main(["compare", "--out", str(existing)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "exists and is not a folder" in err
    assert existing.read_text() == "keep me\n"
    assert main(["run", "go-to-point", "--out", str(existing / "sub")]) == 2
    assert "is not a folder" in capsys.readouterr().err
    assert main(["check", "go-to-point", "--out", str(tmp_path)]) == 2
    assert "is a folder; give a file name" in capsys.readouterr().err


def test_check_and_run_agree_on_a_recording_too_large(tmp_path, capsys):
    # 20,000 s at 1 ms recorded every step: 2e7 rows of 14 columns, far above the budget
    text = QUICK.replace(
        "{duration: 0.5}", "{duration: 20000, record_dt: 0.001, stop_at_goal: false}"
    )
    scen = tmp_path / "big.yaml"
    scen.write_text(text)
    assert main(["check", str(scen)]) == 2
    check_err = capsys.readouterr().err
    out = tmp_path / "o"
    t0 = time.perf_counter()
    assert main(["run", str(scen), "--out", str(out)]) == 2
    run_err = capsys.readouterr().err
    assert time.perf_counter() - t0 < 5.0  # refused before the run, not after it
    assert check_err == run_err
    assert "recording 2e+07 rows" in run_err
    assert "simulation.record_dt" in run_err
    assert not out.exists()


def test_check_announces_the_memory_of_a_large_recording(tmp_path, capsys):
    # 2e6 rows of 14 columns: 2e6 * (3 * 8 * 14 + 24 * 14 + 64) bytes = 1.47 GB, + 0.63 GB base
    text = QUICK.replace(
        "{duration: 0.5}", "{duration: 2000, record_dt: 0.001, stop_at_goal: false}"
    )
    scen = tmp_path / "large.yaml"
    scen.write_text(text)
    assert main(["check", str(scen)]) == 0
    assert "recording 2e+06 rows: about 2.1 GB of memory" in capsys.readouterr().out


def _peak_kib(argv: list[str]) -> int:
    # VmHWM, the high-water mark of this process image's own memory: ru_maxrss would carry
    # the forking parent's (a large pytest process) across exec
    code = (
        "import sys\nfrom diffdrive.cli import main\n"
        f"rc = main({argv!r})\n"
        "hwm = [l for l in open('/proc/self/status') if l.startswith('VmHWM:')][0]\n"
        "print(hwm.split()[1])\nsys.exit(rc)\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=300, check=False
    )
    # 0 goal or 3 timeout (a short run may end before the goal): either way it ran to its end
    assert done.returncode in (0, 3), done.stderr[-2000:]
    return int(done.stdout.split()[-1])


@pytest.mark.slow
def test_run_stays_within_the_memory_it_announces(tmp_path):
    from diffdrive.scenarios import load_scenarios

    sizes = {}
    for rows in (20_000, 200_000):
        scen = tmp_path / f"r{rows}.yaml"
        scen.write_text(
            QUICK.replace(
                "{duration: 0.5}",
                f"{{duration: {rows / 1000}, record_dt: 0.001, stop_at_goal: false}}",
            )
        )
        budget = recording_budget(load_scenarios(str(scen)))
        peak = _peak_kib(["run", str(scen), "--out", str(tmp_path / f"o{rows}"), "--no-plot"])
        assert peak * 1024 <= budget.peak_bytes  # the whole process, under the announcement
        sizes[rows] = (peak * 1024, budget.peak_bytes - BASE_BYTES)
    # and the part that grows with the recording is not under-estimated either
    grown = sizes[200_000][0] - sizes[20_000][0]
    predicted = sizes[200_000][1] - sizes[20_000][1]
    assert grown <= predicted


_INTERRUPTIBLE = textwrap.dedent(
    """
    import sys
    from diffdrive.cli import main
    from diffdrive.sim.slices import reporting

    def first(done, total):
        if done:
            print("running", flush=True)

    sys.argv = ["diffdrive", *sys.argv[1:]]
    with reporting(first):
        sys.exit(main())
    """
)


def _interrupt(tmp_path: Path, scenario_text: str) -> tuple[int, float, str, Path]:
    scen = tmp_path / "long.yaml"
    scen.write_text(scenario_text)
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, "-c", _INTERRUPTIBLE, "run", str(scen), "--out", str(out), "--no-plot"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert proc.stdout is not None
        for _ in range(3):  # inside the compiled loop, slices sized to the machine's pace
            assert proc.stdout.readline() == "running\n"
        time.sleep(0.3)
        t0 = time.monotonic()
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=30)
        took = time.monotonic() - t0
    finally:
        proc.kill()
    return proc.returncode, took, err, out


# 10^5 s at 1 ms, never stopping at the goal: 10^8 plant steps, some tens of seconds whole
LONG = textwrap.dedent(
    """
    controller: {type: cartesian, k_s: 0.4, k_theta: 0.5}
    goal: [1000, 1000]
    simulation: {duration: 100000, dt: 0.001, record_dt: 100, stop_at_goal: false}
    """
)


def test_ctrl_c_stops_a_long_run_within_half_a_second(tmp_path):
    rc, took, err, out = _interrupt(tmp_path, LONG)
    assert rc == 130
    assert took < 0.5
    assert err == "diffdrive: interrupted\n"
    assert not out.exists() or not any(out.iterdir())  # nothing half-written


def test_ctrl_c_stops_a_batch_within_half_a_second(tmp_path):
    rc, took, err, out = _interrupt(tmp_path, LONG + "sweep: {controller.k_s: [0.2, 0.3, 0.4]}\n")
    assert rc == 130
    assert took < 0.5
    assert err == "diffdrive: interrupted\n"
    assert not out.exists() or not any(out.iterdir())


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("a: &a [1, 1]\nb: [*a, *a]\n" + QUICK, "alias"),
        ("robot: {[1, 2]: 3}\n" + QUICK, "a list is used as a key"),
        ('name: "x\\0y"\n' + QUICK, "control character"),
    ],
)
def test_the_console_script_gives_one_line_and_exit_2(tmp_path, text, message):
    scen = tmp_path / "s.yaml"
    scen.write_text(text)
    done = subprocess.run(
        [sys.executable, "-m", "diffdrive.cli", "check", str(scen)],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert done.returncode == 2
    assert done.stderr.count("\n") == 1
    assert message in done.stderr
    assert "Traceback" not in done.stderr


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs named pipes")
def test_the_console_script_refuses_a_fifo_and_a_device_at_once(tmp_path):
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    for path in (str(fifo), "/dev/zero"):
        done = subprocess.run(
            [sys.executable, "-m", "diffdrive.cli", "run", path, "--out", str(tmp_path / "o")],
            capture_output=True,
            text=True,
            timeout=60,
        )
        assert done.returncode == 2
        assert done.stderr.startswith(f"diffdrive: error: {path}: is a")


class _FakeBar:
    """Stands in for rich's Progress: records what the command does with its bar."""

    made: ClassVar[list[_FakeBar]] = []

    def __init__(self, *columns, **kwargs):
        self.updates: list[tuple[int, int]] = []
        self.started = self.stopped = False
        _FakeBar.made.append(self)

    def start(self):
        self.started = True

    def stop(self):
        self.stopped = True

    def add_task(self, description, total):
        self.description = description
        return 0

    def update(self, task, completed, total):
        self.updates.append((completed, total))


def test_the_progress_bar_appears_only_for_runs_longer_than_two_seconds(monkeypatch):
    import rich.progress

    from diffdrive import cli
    from diffdrive.sim import slices

    monkeypatch.setattr(rich.progress, "Progress", _FakeBar)
    clock = [100.0]
    monkeypatch.setattr(time, "monotonic", lambda: clock[0])
    _FakeBar.made.clear()
    with cli._run_progress(True, "running [x]"):
        tick = slices._PROGRESS.get()
        assert tick is not None
        clock[0] += 0.4  # 0.4 s: too early to judge
        tick(100, 1000)
        clock[0] += 0.2  # 0.6 s for 60 %: about 1 s in all, no bar
        tick(600, 1000)
        assert _FakeBar.made == []
    with cli._run_progress(True, "running [x]"):
        tick = slices._PROGRESS.get()
        clock[0] += 0.6  # 0.6 s for 10 %: about 6 s in all, a bar
        tick(100, 1000)
        tick(500, 1000)
    (bar,) = _FakeBar.made
    assert bar.started
    assert bar.stopped  # taken down when the run ends
    assert bar.updates == [(100, 1000), (500, 1000)]
    assert bar.description == "running \\[x]"  # a name is never read as markup
    with cli._run_progress(False, "quiet"):
        assert slices._PROGRESS.get() is None


_REPRODUCE = textwrap.dedent(
    """
    import gc, sys
    from diffdrive.report.build import reproduce

    def done(fig, n, total):
        print("done", fig, flush=True)

    try:
        reproduce(sys.argv[1], only=["fig4.16", "fig4.20", "table4.1"], progress=done)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        gc.freeze()
        sys.exit(130)
    """
)


@pytest.mark.slow
def test_an_interrupted_reproduce_writes_what_finished_and_marks_the_rest(tmp_path):
    out = tmp_path / "report"
    proc = subprocess.Popen(
        [sys.executable, "-c", _REPRODUCE, str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert proc.stdout is not None
        first = proc.stdout.readline()  # the first figure is finished
        assert first.startswith("done ")
        time.sleep(0.3)  # the next one is running now
        t0 = time.monotonic()
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=30)
        took = time.monotonic() - t0
    finally:
        proc.kill()
    assert proc.returncode == 130, err
    assert took < 1.0
    results = json.loads((out / "results.json").read_text())
    assert set(results) == {"fig4.16", "fig4.20", "table4.1"}
    finished = first.split()[1]
    assert results[finished]["verdict"] in ("agrees", "partly", "differs", "new")
    verdicts = [r["verdict"] for r in results.values()]
    assert "interrupted" in verdicts  # the one running and those queued are marked
    assert all(v in ("agrees", "partly", "differs", "new", "interrupted") for v in verdicts)
    assert "interrupted" in (out / "index.html").read_text()
