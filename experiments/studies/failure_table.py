#!/usr/bin/python3
"""The failure study's table (issue 29): per cell of a failure sweep, success, what the survivors
crashed into, and whether they left the failed drones behind.

usage: /usr/bin/python3 experiments/studies/failure_table.py runs/failure [--after 15]

metrics.json says a drone hit "drone" whether the other one had failed or not. This reads each
crash's tick in traj_<seed>.csv and names the nearest other drone then: a failed one (falling,
down or hovering) or a survivor; a collision of two survivors counts for both. "left behind" is
the median, over the episodes still flying then, of the distance from the survivors' centroid to
the first failed drone `--after` seconds after its failure.
"""
import argparse
import csv
import json
import sys
from pathlib import Path

import numpy as np

KINDS = ["failed drone", "survivor", "obstacle", "ground"]


def rows_at(traj, t):
    """agent -> row on the first tick at or after t (the last tick if the episode ended before)."""
    ticks = sorted({row["t"] for row in traj})
    tick = min((s for s in ticks if s >= t - 1e-9), default=ticks[-1])
    return {row["agent"]: row for row in traj if row["t"] == tick}


def nearest_other(traj, agent, t):
    """(distance, failed state) of the drone nearest to `agent` at the crash tick t."""
    rows = rows_at(traj, t)
    me = rows[agent]["p"]
    others = [(np.linalg.norm(r["p"] - me), r["failed"]) for a, r in rows.items() if a != agent and r["failed"] != 4]
    return min(others)


def load_traj(path):
    out = []
    with open(path) as f:
        for row in csv.DictReader(f):
            out.append({"t": round(float(row["t"]), 6), "agent": int(row["agent"]), "failed": int(row["failed"]),
                        "p": np.array([float(row["x"]), float(row["y"]), float(row["z"])])})
    return out


def left_behind(traj, failure, after):
    """Distance from the survivors' centroid to the failed drone `after` s after it failed, or
    None when the episode ended before."""
    t = failure["t"] + after
    if max(row["t"] for row in traj) < t:
        return None
    rows = rows_at(traj, t)
    survivors = [r["p"] for a, r in rows.items() if r["failed"] == 0]
    return float(np.linalg.norm(np.mean(survivors, axis=0) - rows[failure["agent"]]["p"]))


def cell_row(cell, after=15.0):
    episodes = json.loads((cell / "metrics.json").read_text())["episodes"]
    counts = dict.fromkeys(KINDS, 0)
    behind = []
    for e in episodes:
        traj = load_traj(cell / f"traj_{e['seed']}.csv")
        for crash in e.get("crash_log", []):
            if crash["hit"] != "drone":
                counts[crash["hit"]] += 1
                continue
            _, failed = nearest_other(traj, crash["agent"], crash["t"])
            counts["failed drone" if failed else "survivor"] += 1
        if e.get("failed_agents") and (d := left_behind(traj, e["failed_agents"][0], after)) is not None:
            behind.append(d)
    successes = sum(e["success"] for e in episodes)
    gap = f"{np.median(behind):.1f} m ({len(behind)})" if behind else "—"
    return (f"| {cell.name} | {successes}/{len(episodes)} | " + " | ".join(str(counts[k]) for k in KINDS) +
            f" | {gap} |")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("sweep", type=Path, help="a failure sweep's --out folder")
    parser.add_argument("--after", type=float, default=15.0, help="s after the failure for 'left behind'")
    args = parser.parse_args()
    cells = sorted(p.parent for p in args.sweep.glob("*/metrics.json"))
    if not cells:
        sys.exit(f"failure_table.py: no cell with metrics.json under {args.sweep}")
    print("| cell | success | survivor crashes into: " + " | ".join(KINDS) +
          f" | left behind at +{args.after:g} s (episodes) |")
    print("|" + " --- |" * (len(KINDS) + 3))
    for cell in cells:
        print(cell_row(cell, args.after))


if __name__ == "__main__":
    main()
