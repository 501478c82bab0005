"""experiments/studies/failure_table.py on a hand-made cell: a drone crash is put on the failed
drone or on a survivor by who was nearest at the crash tick, and the survivors' distance from
the failed drone is read where the episode still flies."""
import json
import os
import sys

SRC = os.environ["SWARMSIM_SOURCE_DIR"]
sys.path.insert(0, os.path.join(SRC, "experiments", "studies"))
import failure_table  # noqa: E402

HEADER = "t,agent,x,y,z,vx,vy,vz,cmd_x,cmd_y,cmd_z,heading,waypoint,crashed,neighbours,d_obs,failed\n"


def traj(rows):
    return HEADER + "".join(f"{t},{a},{x},{y},3,0,0,0,0,0,0,0,0,0,0,5,{failed}\n" for t, a, x, y, failed in rows)


def test_crashes_are_put_on_the_drone_nearest_at_the_crash_tick(tmp_path):
    cell = tmp_path / "failure.count-1__policy-student"
    cell.mkdir()
    episodes = [
        # Agent 1 runs into agent 0, hovering (3) since before; agent 2, a survivor, is 4 m away.
        {"seed": 0, "success": False, "crash_log": [{"agent": 1, "hit": "drone", "t": 1.05}],
         "failed_agents": [{"agent": 0, "mode": "hover", "t": 0.5}]},
        # Agents 1 and 2 collide; agent 0 has vanished (4) right beside them and does not count.
        {"seed": 1, "success": False, "crash_log": [{"agent": 1, "hit": "drone", "t": 0.95},
                                                    {"agent": 2, "hit": "drone", "t": 0.95}]},
        {"seed": 2, "success": False, "crash_log": [{"agent": 2, "hit": "obstacle", "t": 0.5}]},
        # Agent 0 hovers from 0.5 s; 1 s later the survivors' centroid is (3, 4) m from it.
        {"seed": 3, "success": True, "crash_log": [], "failed_agents": [{"agent": 0, "mode": "hover", "t": 0.5}]},
    ]
    (cell / "metrics.json").write_text(json.dumps({"episodes": episodes}))
    (cell / "traj_0.csv").write_text(traj([(1.0, 0, 0, 0, 3), (1.0, 1, 0.1, 3, 0), (1.0, 2, 5, 0, 0),
                                           (1.1, 0, 0, 0, 3), (1.1, 1, 0.1, 0.5, 0), (1.1, 2, 4, 0.5, 0)]))
    (cell / "traj_1.csv").write_text(traj([(1.0, 0, 0, 0.1, 4), (1.0, 1, 0, 0, 0), (1.0, 2, 0.6, 0, 0)]))
    (cell / "traj_2.csv").write_text(traj([(0.5, 0, 0, 0, 0), (0.5, 1, 2, 0, 0), (0.5, 2, 4, 0, 0)]))
    (cell / "traj_3.csv").write_text(traj([(1.5, 0, 0, 0, 3), (1.5, 1, 2, 4, 0), (1.5, 2, 4, 4, 0),
                                           (2.0, 0, 0, 0, 3), (2.0, 1, 9, 9, 0), (2.0, 2, 9, 9, 0)]))
    # Seed 0 ends at 1.1 s, before 1 s after its failure (0.5 s): not counted.
    row = failure_table.cell_row(cell, after=1.0)
    assert row == "| failure.count-1__policy-student | 1/4 | 1 | 2 | 1 | 0 | 5.0 m (1) |", row
