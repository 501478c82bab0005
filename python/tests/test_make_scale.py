"""experiments/studies/make_scale.py: the committed scale experiments are what it writes, and the
widened forests carry the teacher it names."""
import os
import sys

import pytest
import yaml

SRC = os.environ["SWARMSIM_SOURCE_DIR"]
sys.path.insert(0, os.path.join(SRC, "experiments", "studies"))
import make_scale  # noqa: E402


def test_the_committed_files_are_current():
    stale = [str(p) for p, text in make_scale.files().items() if not p.exists() or p.read_text() != text]
    assert not stale, "rerun /usr/bin/python3 experiments/studies/make_scale.py: " + ", ".join(stale)


def test_only_the_widened_forests_get_the_scale_teacher():
    for path, text in make_scale.files().items():
        e = yaml.safe_load(text)
        n = len(e["scene"]["starts"])
        widened_forest = path.name.startswith("forest_") and n > 5
        expert = e.get("expert", {})
        for key, value in make_scale.FOREST_TEACHER.items():
            assert (expert.get(key) == value) == widened_forest, f"{path.name}: expert.{key}"


def test_check_names_a_stale_file(tmp_path, monkeypatch):
    path, text = next(iter(make_scale.files().items()))
    fake = tmp_path / path.name
    fake.write_text(text + "# edited by hand\n")
    monkeypatch.setattr(make_scale, "files", lambda: {fake: text})
    monkeypatch.setattr(make_scale, "ROOT", tmp_path)
    monkeypatch.setattr(sys, "argv", ["make_scale.py", "--check"])
    with pytest.raises(SystemExit, match=path.name):
        make_scale.main()
    assert fake.read_text() == text + "# edited by hand\n"  # --check never writes
