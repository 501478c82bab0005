"""experiments/plot.py --against on hand-made cells: a vector axis (wind.mean) is drawn by its
length and a range at its middle, a value that is neither is refused with the file and key, and
two students are never pooled into one point."""
import json
import os
import sys

import pytest
import yaml

SRC = os.environ["SWARMSIM_SOURCE_DIR"]
sys.path.insert(0, os.path.join(SRC, "experiments"))
import plot  # noqa: E402


def make_cell(root, name, wind, successes, policy="expert"):
    cell = root / name
    cell.mkdir()
    config = {"scene": {"name": "street"}, "policy": policy, "wind": {"mean": wind}}
    (cell / "config.yaml").write_text(yaml.safe_dump(config))
    episodes = [{"success": s, "d_min_uav": 1.0} for s in successes]
    (cell / "metrics.json").write_text(json.dumps({"episodes": episodes}))


def test_vector_axis_is_its_length(tmp_path):
    make_cell(tmp_path, "calm", [0, 0, 0], [True])
    make_cell(tmp_path, "wind", [3, 4, 0], [True, False])
    rows = plot.study_rows([tmp_path], "wind.mean")
    assert sorted(rows) == [("street", "expert", 0.0), ("street", "expert", 5.0)]
    assert [e["success"] for e in rows[("street", "expert", 5.0)]] == [True, False]


def test_range_axis_is_its_middle_and_keeps_its_spelling(tmp_path):
    make_cell(tmp_path, "narrow", 11, [True])
    make_cell(tmp_path, "drawn", [14, 20], [True, False])
    make_cell(tmp_path, "middle", 17, [False])
    rows = plot.study_rows([tmp_path], "wind.mean")
    points = sorted(group[-1] for group in rows)
    assert [float(p) for p in points] == [11.0, 17.0, 17.0] and len(rows) == 3  # the range is not pooled with the fixed 17
    drawn = [p for p in points if f"{p:g}" == "14-20"]
    assert len(drawn) == 1 and float(drawn[0]) == 17.0
    assert [e["success"] for e in rows[("street", "expert", drawn[0])]] == [True, False]


def test_non_numeric_axis_names_file_and_key(tmp_path):
    make_cell(tmp_path, "bad", "strong", [True])
    with pytest.raises(SystemExit) as e:
        plot.study_rows([tmp_path], "wind.mean")
    assert "bad/config.yaml" in str(e.value) and "'wind.mean'" in str(e.value)


def test_two_students_at_one_point_are_refused_unless_split(tmp_path):
    make_cell(tmp_path, "policy-student-a", 2.0, [True], "student:a.weights")
    make_cell(tmp_path, "policy-student-b", 2.0, [False], "student:b.weights")
    with pytest.raises(SystemExit) as e:
        plot.study_rows([tmp_path], "wind.mean")
    assert "a.weights" in str(e.value) and "b.weights" in str(e.value) and "--by policy" in str(e.value)
    rows = plot.study_rows([tmp_path], "wind.mean", by=["policy"])
    assert sorted(rows) == [("street", "student", "student:a.weights", 2.0), ("street", "student", "student:b.weights", 2.0)]
