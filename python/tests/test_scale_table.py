"""experiments/studies/scale_table.py on hand-made cells: the swarm size comes from the scene's
starts, collisions are per drone and simulated minute."""
import json
import os
import sys

import pytest
import yaml

SRC = os.environ["SWARMSIM_SOURCE_DIR"]
sys.path.insert(0, os.path.join(SRC, "experiments", "studies"))
import scale_table  # noqa: E402


def make_cell(root, name, drones, policy, episodes, seed=0, **extra):
    cell = root / name
    cell.mkdir(parents=True)
    config = {"scene": {"name": f"forest_{drones}", "starts": [[float(i), 0.0, 3.0] for i in range(drones)]},
              "policy": policy, "seed": seed, "episodes": len(episodes), **extra}
    (cell / "config.yaml").write_text(yaml.safe_dump(config))
    (cell / "metrics.json").write_text(json.dumps({"episodes": episodes}))


def episode(success, crashes, sim_s, d_min_obs=1.5, seed=0):
    return {"seed": seed, "success": success, "crashes": crashes, "sim_time_s": sim_s,
            "d_min_obs": d_min_obs, "d_min_uav": 1.0, "d_g": 2.0, "phi_order": 0.9, "speed": 1.8}


def test_rows_per_size_with_rates_per_drone_minute(tmp_path):
    # 10 drones: 2 crashes over 60 + 30 simulated seconds = 2 / (10 * 1.5 min).
    make_cell(tmp_path, "base-forest_10__policy-expert", 10, "expert",
              [episode(True, 0, 60.0, d_min_obs=1.0, seed=20), episode(False, 2, 30.0, d_min_obs=2.0, seed=21)])
    # 5 drones, a student: no crash.
    make_cell(tmp_path, "base-forest_5__policy-student-forest", 5, "student:policies/models/forest.weights",
              [episode(True, 0, 90.0)])
    (tmp_path / "unfinished").mkdir()  # a cell with neither file is skipped
    rows = scale_table.rows_of(tmp_path)
    assert [(r["policy"], r["drones"]) for r in rows] == [("expert", 10), ("student", 5)]
    expert, student = rows
    assert expert["family"] == "forest" and expert["success"] == 1 and expert["episodes"] == 2
    assert abs(expert["collisions"] - 2 / 15) < 1e-12
    assert abs(expert["d_min_obs"] - 1.5) < 1e-12
    assert student["collisions"] == 0
    table = scale_table.markdown(rows)
    assert "| forest | expert | 10 | 20-21 | 1/2 | 1.500 | 1.000 | 2.000 | 0.900 | 1.800 | 0.1333 |" in table, table
    out = tmp_path / "not" / "made" / "scale_study.png"  # --out may name a folder yet to exist
    scale_table.plot(rows, out)
    assert out.stat().st_size > 10000


def test_chunks_of_one_cell_make_one_row(tmp_path):
    for first in (0, 4, 12):  # seeds 0-7 and 12-15, as an eval run in chunks of four writes them
        make_cell(tmp_path / "chunks", f"seeds_{first}", 20, "expert",
                  [episode(k != 13, int(k == 13), 60.0, seed=k) for k in range(first, first + 4)], seed=first)
    (row,) = scale_table.rows_of(tmp_path)
    assert (row["drones"], row["episodes"], row["success"], row["seeds"]) == (20, 12, 11, "0-7, 12-15")
    assert abs(row["collisions"] - 1 / (20 * 12.0)) < 1e-12


def test_cells_of_one_size_under_other_configs_are_refused(tmp_path):
    make_cell(tmp_path, "a", 10, "expert", [episode(True, 0, 60.0)])
    make_cell(tmp_path, "b", 10, "expert", [episode(True, 0, 60.0, seed=1)], seed=1, expert={"v_ref": 1.5})
    with pytest.raises(SystemExit, match="different configs"):
        scale_table.rows_of(tmp_path)
