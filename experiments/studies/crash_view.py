#!/usr/bin/python3
"""Who could see whom before each drone-drone crash (issue 24): for the first drone-drone crash of
every episode of a run folder, the share of the preceding window during which each drone of the
pair had the other inside its gray camera.

usage: /usr/bin/python3 experiments/studies/crash_view.py RUN_DIR [--window 2.0] [--stacking]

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
    args = parser.parse_args()
    rows = pair_crashes(args.run, args.window)
    print(f"| seed | t (s) | pair | first sees second | second sees first |\n| --- | --- | --- | --- | --- |")
    for seed, t, a, b, ab, ba in rows:
        print(f"| {seed} | {t:.1f} | {a}-{b} | {100 * ab:.0f} % | {100 * ba:.0f} % |")
    most = sum(max(ab, ba) >= 0.5 for *_, ab, ba in rows)
    never = sum(max(ab, ba) == 0 for *_, ab, ba in rows)
    print(f"\n{len(rows)} drone-drone crashes; in {most} one drone had the other in view for half of the last "
          f"{args.window:g} s or more; in {never} neither saw the other.")
    if args.stacking:
        share, median, p90 = stacking(args.run)
        print(f"stacked pair-ticks {100 * share:.1f} %; height spread median {median:.2f} m, p90 {p90:.2f} m")


if __name__ == "__main__":
    main()
