"""experiments/studies/crash_view.py on a hand-made run: the camera test against known bearings,
and a crash where one drone flew into another that sat ahead of it the whole time; obstacle crashes
in the depth camera or beside it."""
import json
import math
import os
import sys

import pytest
import yaml

SRC = os.environ["SWARMSIM_SOURCE_DIR"]
sys.path.insert(0, os.path.join(SRC, "experiments", "studies"))
import crash_view  # noqa: E402

PINHOLE = {"projection": "pinhole", "hfov_deg": 120, "width": 720, "height": 540}


def test_pinhole_and_panorama_bounds():
    east = 0.0
    assert crash_view.in_view(PINHOLE, east, [1, math.tan(math.radians(59)), 0])
    assert not crash_view.in_view(PINHOLE, east, [1, math.tan(math.radians(61)), 0])
    assert not crash_view.in_view(PINHOLE, east, [-1, 0, 0])  # behind
    assert crash_view.in_view(PINHOLE, math.pi / 2, [0, 1, 0])  # heading north, drone north
    # 540/720 of tan(60 deg): the vertical half-angle is 52.4 deg
    assert crash_view.in_view(PINHOLE, east, [1, 0, math.tan(math.radians(52))])
    assert not crash_view.in_view(PINHOLE, east, [1, 0, math.tan(math.radians(53))])
    pano = {"projection": "equirectangular", "hfov_deg": 360, "width": 720, "height": 360}
    assert crash_view.in_view(pano, east, [-1, 0.01, 0])
    assert crash_view.in_view(pano, east, [0.01, 0, 1])


def test_rear_end_crash_is_seen_by_the_follower_only(tmp_path):
    # Agent 1 follows agent 0 eastwards, 3 m behind and closing; agent 2 is far off. Both face east.
    lines = ["t,agent,x,y,z,heading"]
    for k in range(31):
        t = 0.1 * k
        for agent, x in ((0, 10.0 + 0.1 * t), (1, 7.0 + 1.0 * t), (2, 50.0)):
            lines.append(f"{t:.2f},{agent},{x},0,3,0")
    (tmp_path / "traj_7.csv").write_text("\n".join(lines) + "\n")
    (tmp_path / "config.yaml").write_text(yaml.safe_dump({"sensors": {"gray": PINHOLE}}))
    log = [{"agent": 1, "t": 3.0, "hit": "drone"}, {"agent": 2, "t": 1.0, "hit": "obstacle"}]
    episodes = [{"seed": 7, "crash_log": log}, {"seed": 8, "crash_log": []}]
    (tmp_path / "metrics.json").write_text(json.dumps({"episodes": episodes}))
    rows = crash_view.pair_crashes(tmp_path, 2.0)
    assert len(rows) == 1
    seed, t, a, b, ab, ba = rows[0]
    assert (seed, a, b) == (7, 1, 0)
    assert ab == 1.0 and ba == 0.0


def test_stacking_counts_a_pair_above_another(tmp_path):
    # Ticks 0-11: agent 1 sits 0.5 m above agent 0 (stacked); ticks 12-19: 2 m beside it, level.
    lines = ["t,agent,x,y,z,heading"]
    for k in range(20):
        up, side = (0.5, 0.0) if k < 12 else (0.0, 2.0)
        lines += [f"{0.1 * k:.2f},0,0,0,3,0", f"{0.1 * k:.2f},1,{side},0,{3 + up},0"]
    (tmp_path / "traj_0.csv").write_text("\n".join(lines) + "\n")
    share, median, p90 = crash_view.stacking(tmp_path)
    assert share == 0.6
    assert median == 0.5 and p90 == 0.5


def test_obstacle_crash_ahead_is_in_the_depth_camera_and_one_beside_is_not(tmp_path):
    # Seed 3: agent 0 flies east at 2 m/s into a trunk (radius 0.5) at x = 10, reaching its surface
    # at t = 2.5. Seed 4 drew its own scene: agent 0 flies north and drifts east into a trunk
    # beside it, at x = 20, which config.yaml's scene does not have.
    trunk = {"x": 10.0, "y": 0.0, "radius": 0.5, "height": 12}
    ahead, beside = ["t,agent,x,y,z,heading"], ["t,agent,x,y,z,heading"]
    for k in range(26):
        t = 0.1 * k
        ahead.append(f"{t:.2f},0,{4.5 + 2.0 * t},0,3,0")
        beside.append(f"{t:.2f},0,{19.5 - 0.2 * (2.5 - t)},{-0.5 + 0.1 * t},3,{math.pi / 2}")
    (tmp_path / "traj_3.csv").write_text("\n".join(ahead) + "\n")
    (tmp_path / "traj_4.csv").write_text("\n".join(beside) + "\n")
    (tmp_path / "scene_4.yaml").write_text(yaml.safe_dump({"cylinders": [dict(trunk, x=20.0)]}))
    depth = {"width": 224, "height": 224, "hfov_deg": 90}  # pinhole unless said
    far = {"x": 40.0, "y": 40.0, "radius": 1.0, "height": 12}
    (tmp_path / "config.yaml").write_text(yaml.safe_dump({"sensors": {"depth": depth},
                                                          "scene": {"cylinders": [far, trunk]}}))
    episodes = [{"seed": s, "crash_log": [{"agent": 0, "t": 2.5, "hit": "obstacle"}]} for s in (3, 4)]
    (tmp_path / "metrics.json").write_text(json.dumps({"episodes": episodes}))
    (head_on, start, closing, seen), (side, side_start, _, side_seen) = [
        (r[0], *r[3:]) for r in crash_view.obstacle_crashes(tmp_path, 2.0)]
    assert (head_on, side) == (3, 4)
    assert side_start < 1.0  # the drawn trunk, not config.yaml's 9 m away
    assert start == pytest.approx(4.0) and closing == pytest.approx(2.0)
    assert seen == 1.0 and side_seen == 0.0
