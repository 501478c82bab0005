"""experiments/studies/sensing_table.py on hand-made cells: a study folder's perturbation is its
one axis besides base and policy, the street's two students stay apart by their base, and each
line has one colour in every panel."""
import json
import os
import sys

import pytest
import yaml

SRC = os.environ["SWARMSIM_SOURCE_DIR"]
sys.path.insert(0, os.path.join(SRC, "experiments", "studies"))
import sensing_table  # noqa: E402


def make_cell(study, base, policy, key, level, successes, d_min_uav=1.0):
    name = f"base-{base}__policy-{policy.split(':')[0]}__{key}-{level:g}"
    cell = study / name
    cell.mkdir(parents=True)
    section, leaf = key.split(".")
    config = {"scene": {"name": "street"}, "policy": policy, section: {leaf: level}}
    (cell / "config.yaml").write_text(yaml.safe_dump(config))
    keys = [["base", f"../../{base}.yaml"], ["policy", policy], [key, str(level)]]
    (cell / "cell.json").write_text(json.dumps({"keys": keys, "name": name}))
    episodes = [{"success": s, "d_min_uav": d_min_uav} for s in successes]
    (cell / "metrics.json").write_text(json.dumps({"episodes": episodes}))


def test_table_per_perturbation_with_students_apart(tmp_path):
    study = tmp_path / "miss"
    key = "sensors.detection_dropout"
    for base in ("street", "street_forward"):
        make_cell(study, base, f"student:{base}.weights", key, 0, [True, True])
    make_cell(study, "street", "student:street.weights", key, 0.4, [True, False], d_min_uav=0.5)
    assert sensing_table.perturbation(study) == key
    lines = sensing_table.study_lines(study, key)
    assert sorted(lines) == [("street", "student"), ("street_forward", "student")]
    table = sensing_table.markdown(key, lines)
    assert "| street student | 2/2 (1.000) | 1/2 (0.500) |" in table
    assert "| street_forward student | 2/2 (1.000) | — |" in table


def test_two_axes_are_refused(tmp_path):
    cell = tmp_path / "odd" / "c"
    cell.mkdir(parents=True)
    keys = [["base", "a.yaml"], ["seed", "0"], ["episodes", "2"]]
    (cell / "cell.json").write_text(json.dumps({"keys": keys, "name": "c"}))
    with pytest.raises(SystemExit) as e:
        sensing_table.perturbation(tmp_path / "odd")
    assert "expected one axis" in str(e.value)


def test_a_line_keeps_its_colour_in_panels_where_others_are_missing():
    students = {("forest", "student"): [], ("street", "student"): []}
    with_expert = {("forest", "expert"): [], **students}
    colours = sensing_table.line_colours([("a", students), ("b", with_expert)])
    assert len(set(colours.values())) == 3
    assert colours == sensing_table.line_colours([("b", with_expert), ("a", students)])
