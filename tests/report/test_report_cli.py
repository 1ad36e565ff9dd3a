"""``diffdrive reproduce`` ends with the same tables as the page, whole when piped."""

import json

from diffdrive.cli import main
from diffdrive.report.tables import format_value


def test_reproduce_prints_the_figure_tables(tmp_path, capsys):
    assert main(["reproduce", "--out", str(tmp_path), "--only", "fig5.6"]) == 0
    out = capsys.readouterr().out
    data = json.loads((tmp_path / "results.json").read_text())
    rows = data["fig5.6"]["rows"]
    assert rows
    for row in rows:
        assert row["quantity"].split()[0] in out
        assert format_value(row["ours"]) in out  # the value the page shows, rounded alike
    assert "sigma as d_o grows" in out
    assert "…" not in out  # folded, never cut
    assert max(len(line) for line in out.splitlines()) <= 100  # piped: 100 columns
    assert "Where the thesis is wrong" in out
    assert "by verdict" in out
