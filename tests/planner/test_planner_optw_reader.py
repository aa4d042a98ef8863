"""Strict OPTW reader: every defect is an OptwFormatError naming file, line, column and field."""

from __future__ import annotations

import numpy as np
import pytest

from planner.optw import OptwFormatError, read_optw

GOOD = """1 3 3 1
0 0
0 50.0 50.0 0 0 0 0 0 200
1 60.0 50.0 10 5 0 0 0 100
2 50.0 61.5 10 7 1 2 3 4 20 120

3 40.0 50.0 10 9 0 1 8 0 150
"""


def lines_with(line_no: int, text: str | None) -> str:
    """GOOD with 1-based line `line_no` replaced by `text` (None: removed)."""
    rows = GOOD.splitlines()
    if text is None:
        del rows[line_no - 1]
    else:
        rows[line_no - 1] = text
    return "\n".join(rows) + "\n"


def test_good_file_reads_with_blank_line_and_variable_lists(tmp_path):
    f = tmp_path / "good.txt"
    f.write_text(GOOD)
    inst = read_optw(f)
    assert inst.xy.shape == (4, 2) and inst.time_budget == 200.0
    assert inst.profit.tolist() == [0, 5, 7, 9] and inst.open_t.tolist() == [0, 0, 20, 0]
    assert inst.close_t.tolist() == [200, 100, 120, 150] and inst.decimals == 1


CASES = [
    # (line to change, new text, expected line, column, field, words in the reason)
    (1, "1 2 2 1", 7, 0, "N (customers)", "says 2 customers, the file has 3"),  # header smaller
    (1, "1 4 4 1", 7, 0, "N (customers)", "says 4 customers, the file has 3"),  # header larger
    (1, "1 3 3.5 1", 1, 3, "N (customers)", "must be an integer"),
    (1, "1 3 3", 1, 0, "header", "need 4 numbers"),
    (4, "1 60.0 50.0 -1 5 0 0 0 100", 4, 4, "d (service)", "must be >= 0"),
    (4, "1 60.0 50.0 10 -5 0 0 0 100", 4, 5, "S (profit)", "must be >= 0"),
    (4, "1 60.0 50.0 10 5 0 0 -3 100", 4, 8, "O (window open)", "must be >= 0"),
    (4, "1 60.0 50.0 10 5 0 0 100 90", 4, 9, "C (window close)", "reversed"),
    (4, "1 60.0 50.0 10 5 0 0 -20 -10", 4, 8, "O (window open)", "must be >= 0"),
    (4, "1.5 60.0 50.0 10 5 0 0 0 100", 4, 1, "i", "must be an integer"),
    (4, "2 60.0 50.0 10 5 0 0 0 100", 4, 1, "i", "vertex 1 expected"),
    (4, "1 nan 50.0 10 5 0 0 0 100", 4, 2, "x", "finite"),
    (4, "1 60.0 inf 10 5 0 0 0 100", 4, 3, "y", "finite"),
    (4, "1 60.0 50.0 nan 5 0 0 0 100", 4, 4, "d (service)", "finite"),
    (4, "1 60.0 50.0 10 NaN 0 0 0 100", 4, 5, "S (profit)", "finite"),
    (4, "1 60.0 50.0 10 5 0 0 0 inf", 4, 9, "C (window close)", "finite"),
    (4, "1 60.0 50.0 10 5 0 0 -inf 100", 4, 8, "O (window open)", "finite"),
    (3, "0 50.0 50.0 0 0 0 0 0 nan", 3, 9, "C (window close)", "finite"),
    (2, "nan 0", 2, 1, "D Q", "finite"),
    (1, "1 inf 3 1", 1, 2, "v", "finite"),
    (4, "1 60.0 50.0 10 5 100", 4, 0, "vertex line", "6 columns"),  # missing columns
    (4, "1 60.0 50.0 10 5 0 2 1 0 100", 4, 0, "vertex line", "a = 2 combinations"),
    (5, "2 50.0 61.5 10 7 1 2 3 4.5 20 120", 5, 9, "list (combination)", "integer"),
    (4, "1 60.0 50.0 10 5 0 -1 0 100", 4, 7, "a (combinations)", "must be >= 0"),
    (3, "0 50.0 50.0 0 0 0 0 0 0", 3, 9, "C (window close)", "time budget"),
]


@pytest.mark.parametrize(("line", "text", "want_line", "col", "field", "words"), CASES)
def test_each_defect_names_file_line_column_field(tmp_path, line, text, want_line, col, field,
                                                   words):
    f = tmp_path / "inst.txt"
    f.write_text(lines_with(line, text))
    with pytest.raises(OptwFormatError) as info:
        read_optw(f)
    err = info.value
    assert (err.path, err.line, err.column, err.field) == (str(f), want_line, col, field)
    assert words in err.reason
    where = f"{f}:{want_line}" + (f":{col}" if col else "")
    assert str(err).startswith(f"{where}: {field}: ") and "\n" not in str(err)
    assert isinstance(err, ValueError)  # callers catching ValueError still catch it


@pytest.mark.parametrize("text", ["", "\n  \n\n"])
def test_empty_file(tmp_path, text):
    f = tmp_path / "empty.txt"
    f.write_text(text)
    with pytest.raises(OptwFormatError, match=r"empty.txt:1: file: empty"):
        read_optw(f)


def test_header_only_and_no_vertices(tmp_path):
    f = tmp_path / "h.txt"
    f.write_text("1 3 3 1\n")
    with pytest.raises(OptwFormatError, match="ends after the header"):
        read_optw(f)
    f.write_text("1 3 3 1\n0 0\n")
    with pytest.raises(OptwFormatError, match="says 3 customers, the file has 0"):
        read_optw(f)


def test_binary_file(tmp_path):
    f = tmp_path / "b.txt"
    f.write_bytes(b"\xff\xfe\x00\x81")
    with pytest.raises(OptwFormatError, match="not a text file"):
        read_optw(f)


def test_extra_customers_are_no_longer_dropped(tmp_path):
    """The old reader kept the first N vertex lines; the committed files must all pass strictly."""
    from pathlib import Path

    for f in sorted((Path(__file__).parent / "data").glob("optw_*.txt")):
        inst = read_optw(f)
        n_lines = sum(1 for ln in f.read_text().splitlines() if ln.strip()) - 2
        assert len(inst.profit) == n_lines
        assert np.all(np.isfinite(inst.xy)) and np.all(inst.close_t >= inst.open_t)


def test_cli_reports_one_line_exit_2(tmp_path):
    import subprocess
    import sys

    f = tmp_path / "nan.txt"
    f.write_text(lines_with(4, "1 nan 50.0 10 5 0 0 0 100"))
    proc = subprocess.run([sys.executable, "-m", "bench", "plan", "--optw", str(f)],
                          capture_output=True, text=True)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert proc.stderr.count("\n") == 1 and f"{f}:4:2: x: must be finite" in proc.stderr
