#!/usr/bin/python3
"""Who could see whom before each drone-drone crash (issue 24): for the first drone-drone crash of
every episode of a run folder, the share of the preceding window during which each drone of the
pair had the other inside its gray camera (and, with --obstacles, what the depth camera saw
before each obstacle crash).

usage: /usr/bin/python3 experiments/studies/crash_view.py RUN_DIR [--window 2.0] [--stacking] [--obstacles]

RUN_DIR is a `swarmsim eval --out` folder (metrics.json with crash_log, config.yaml, traj_<seed>.csv).
The partner is the nearest drone at the crash tick. A drone is in view when its centre projects
inside the camera (sensors.gray: pinhole or equirectangular, hfov_deg, width x height) mounted
along the body x axis, at the trajectory's heading (the yaw set-point L_i of eq. 2, glances included;
the body follows it with the attitude loop's lag); roll and pitch are left out, so this is a level
drone's view. A pair that neither saw is a crash the camera could not have prevented; a pair
where one drone had the other in view for most of the window is one the student did not avoid.
--stacking adds how often the swarm flies stacked, out of each other's cameras: the share of
pair-ticks with two drones under 1 m apart horizontally and over 0.3 m apart vertically, and the
median and 90th percentile of the height spread (highest minus lowest drone at a tick).
--obstacles adds the first obstacle crash of every episode: the obstacle hit (the one whose
surface is nearest the drone at the crash), how far its surface was at the start of the window,
how fast that distance closed, and the share of the window during which the obstacle's nearest
point (a trunk's axis at the drone's height, a box's point nearest the drone) was inside the depth
camera (sensors.depth). An obstacle in view all along that closed at flying speed is one the
policy saw and did not avoid. The scene is the episode's scene_<seed>.yaml when the run drew one,
else config.yaml's.
"""
import argparse
import csv
import json
import math
import sys
from pathlib import Path

import yaml


def in_view(gray, heading, offset):
    """Whether a point at offset (world x, y, z from the camera) projects inside the gray camera."""
    c, s = math.cos(heading), math.sin(heading)
    fwd = c * offset[0] + s * offset[1]
    left = -s * offset[0] + c * offset[1]
    up = offset[2]
    half_h = math.radians(gray["hfov_deg"]) / 2
    if gray["projection"] == "pinhole":
        tan_v = math.tan(half_h) * gray["height"] / gray["width"]
        return fwd > 0 and abs(left) <= fwd * math.tan(half_h) and abs(up) <= fwd * tan_v
    half_v = half_h * gray["height"] / gray["width"]  # equirectangular: square angular pixels
    return (abs(math.atan2(left, fwd)) <= half_h
            and abs(math.atan2(up, math.hypot(fwd, left))) <= half_v)


def load_ticks(path):
    """t -> agent -> (position, heading), from a trajectory CSV."""
    ticks = {}
    with open(path) as f:
        for r in csv.DictReader(f):
            pos = (float(r["x"]), float(r["y"]), float(r["z"]))
            ticks.setdefault(float(r["t"]), {})[int(r["agent"])] = (pos, float(r["heading"]))
    return ticks


def seen_share(ticks, gray, viewer, other, t0, t1):
    """Share of the ticks in [t0, t1] at which viewer had other in view."""
    hits = [in_view(gray, ticks[t][viewer][1], [b - a for a, b in zip(ticks[t][viewer][0], ticks[t][other][0])])
            for t in sorted(ticks) if t0 <= t <= t1 and viewer in ticks[t] and other in ticks[t]]
    return sum(hits) / len(hits) if hits else 0.0


def pair_crashes(run, window):
    """[(seed, t, agent, partner, agent_sees_partner, partner_sees_agent)] per episode's first
    drone-drone crash."""
    config = yaml.safe_load((run / "config.yaml").read_text())
    gray = config["sensors"]["gray"]
    metrics = json.loads((run / "metrics.json").read_text())
    rows = []
    for episode in metrics["episodes"]:
        log = episode.get("crash_log")
        if log is None:
            sys.exit(f"crash_view.py: {run / 'metrics.json'}: episodes have no crash_log (rerun the eval)")
        drone = [c for c in log if c["hit"] == "drone"]
        if not drone:
            continue
        crash = min(drone, key=lambda c: c["t"])
        ticks = load_ticks(run / f"traj_{episode['seed']}.csv")
        t = min(ticks, key=lambda s: abs(s - crash["t"]))
        a = crash["agent"]
        pos = ticks[t][a][0]
        partner = min((j for j in ticks[t] if j != a), key=lambda j: math.dist(pos, ticks[t][j][0]))
        rows.append((episode["seed"], crash["t"], a, partner,
                     seen_share(ticks, gray, a, partner, t - window, t),
                     seen_share(ticks, gray, partner, a, t - window, t)))
    return rows


def nearest_point(obstacle, pos):
    """The point of a cylinder's axis at pos's height, or of a box, that is nearest pos, and the
    distance from pos to the obstacle's surface (negative inside)."""
    if "radius" in obstacle:
        axis = (obstacle["x"], obstacle["y"], pos[2])
        return axis, math.dist(pos[:2], axis[:2]) - obstacle["radius"]
    point = tuple(min(max(p, lo), hi) for p, lo, hi in zip(pos, obstacle["min"], obstacle["max"]))
    return point, math.dist(pos, point)


def obstacle_crashes(run, window):
    """[(seed, t, agent, surface distance at t - window, closing speed, share in the depth camera)]
    per episode's first obstacle crash."""
    config = yaml.safe_load((run / "config.yaml").read_text())
    depth = dict(config["sensors"]["depth"], projection=config["sensors"]["depth"].get("projection", "pinhole"))
    metrics = json.loads((run / "metrics.json").read_text())
    rows = []
    for episode in metrics["episodes"]:
        hits = [c for c in episode.get("crash_log") or [] if c["hit"] == "obstacle"]
        if not hits:
            continue
        crash = min(hits, key=lambda c: c["t"])
        drawn = run / f"scene_{episode['seed']}.yaml"
        scene = yaml.safe_load(drawn.read_text()) if drawn.exists() else config["scene"]
        obstacles = (scene.get("cylinders") or []) + (scene.get("boxes") or [])
        ticks = load_ticks(run / f"traj_{episode['seed']}.csv")
        a = crash["agent"]
        t = min(ticks, key=lambda s: abs(s - crash["t"]))
        hit = min(obstacles, key=lambda o: nearest_point(o, ticks[t][a][0])[1])
        window_ticks = [s for s in sorted(ticks) if t - window <= s <= t and a in ticks[s]]
        seen = [in_view(depth, ticks[s][a][1], [q - p for p, q in zip(ticks[s][a][0], nearest_point(hit, ticks[s][a][0])[0])])
                for s in window_ticks]
        start = nearest_point(hit, ticks[window_ticks[0]][a][0])[1]
        end = nearest_point(hit, ticks[t][a][0])[1]
        span = t - window_ticks[0]
        rows.append((episode["seed"], crash["t"], a, start, (start - end) / span if span > 0 else 0.0,
                     sum(seen) / len(seen)))
    return rows


def stacking(run, horizontal=1.0, vertical=0.3):
    """(stacked share of pair-ticks, median height spread, 90th percentile) over every trajectory."""
    stacked = pairs = 0
    spreads = []
    for path in sorted(run.glob("traj_*.csv")):
        for agents in load_ticks(path).values():
            pos = [p for p, _ in agents.values()]
            spreads.append(max(p[2] for p in pos) - min(p[2] for p in pos))
            for i, a in enumerate(pos):
                for b in pos[i + 1:]:
                    pairs += 1
                    stacked += math.hypot(a[0] - b[0], a[1] - b[1]) < horizontal and abs(a[2] - b[2]) > vertical
    if not spreads:
        sys.exit(f"crash_view.py: {run}: no traj_*.csv")
    spreads.sort()
    return stacked / pairs if pairs else 0.0, spreads[len(spreads) // 2], spreads[int(0.9 * (len(spreads) - 1))]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run", type=Path)
    parser.add_argument("--window", type=float, default=2.0, help="s before the crash (default 2)")
    parser.add_argument("--stacking", action="store_true", help="also how often drones fly stacked")
    parser.add_argument("--obstacles", action="store_true", help="also what the depth camera saw before obstacle crashes")
    args = parser.parse_args()
    rows = pair_crashes(args.run, args.window)
    print(f"| seed | t (s) | pair | first sees second | second sees first |\n| --- | --- | --- | --- | --- |")
    for seed, t, a, b, ab, ba in rows:
        print(f"| {seed} | {t:.1f} | {a}-{b} | {100 * ab:.0f} % | {100 * ba:.0f} % |")
    most = sum(max(ab, ba) >= 0.5 for *_, ab, ba in rows)
    never = sum(max(ab, ba) == 0 for *_, ab, ba in rows)
    print(f"\n{len(rows)} drone-drone crashes; in {most} one drone had the other in view for half of the last "
          f"{args.window:g} s or more; in {never} neither saw the other.")
    if args.obstacles:
        hits = obstacle_crashes(args.run, args.window)
        print(f"\n| seed | t (s) | agent | surface {args.window:g} s before (m) | closing (m/s) | in the depth camera |\n"
              f"| --- | --- | --- | --- | --- | --- |")
        for seed, t, a, start, closing, share in hits:
            print(f"| {seed} | {t:.1f} | {a} | {start:.2f} | {closing:.2f} | {100 * share:.0f} % |")
        seen = sum(share >= 0.5 for *_, share in hits)
        print(f"\n{len(hits)} obstacle crashes; in {seen} the obstacle was in the depth camera for half of the last "
              f"{args.window:g} s or more.")
    if args.stacking:
        share, median, p90 = stacking(args.run)
        print(f"stacked pair-ticks {100 * share:.1f} %; height spread median {median:.2f} m, p90 {p90:.2f} m")


if __name__ == "__main__":
    main()
