"""The training example runs (quick settings) and its success rate rises."""

from __future__ import annotations

import importlib.util
from pathlib import Path

EXAMPLE = Path(__file__).resolve().parents[2] / "docs" / "examples" / "train_gotopose.py"


def test_training_example_success_rate_rises(capsys):
    spec = importlib.util.spec_from_file_location("train_gotopose", EXAMPLE)
    assert spec is not None
    assert spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    rates = mod.train(iterations=10, n_envs=128, seed=0)
    # the untrained policy (W = 0, pure noise) never arrives within the 0.05 m and 0.3 rad
    # tolerances; after ten updates most episodes do
    assert rates[0] == 0.0
    assert rates[-1] > 0.3
    assert mod.main(["--quick"]) == 0
    assert "success rate: first iteration 0.0%" in capsys.readouterr().out
