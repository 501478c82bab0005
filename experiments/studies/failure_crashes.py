#!/usr/bin/python3
"""Who the survivors crash into, per cell of a failure sweep (issue 29).

usage: /usr/bin/python3 experiments/studies/failure_crashes.py runs/failure

metrics.json says a drone hit "drone" whether the other one had failed or not. This reads each
crash's tick in traj_<seed>.csv and names the nearest other drone then: a failed one (falling,
down or hovering) or a survivor. Prints one markdown row per cell: success, and every survivor
crash by what it hit.
"""
import csv
import json
import sys
from pathlib import Path

import numpy as np

KINDS = ["failed drone", "survivor", "obstacle", "ground"]


def nearest_other(traj, agent, t):
    """(distance, failed state) of the drone nearest to `agent` on the first row at or after t."""
    ticks = sorted({row["t"] for row in traj})
    tick = min((s for s in ticks if s >= t - 1e-9), default=ticks[-1])
    rows = {row["agent"]: row for row in traj if row["t"] == tick}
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


def cell_row(cell):
    episodes = json.loads((cell / "metrics.json").read_text())["episodes"]
    counts = dict.fromkeys(KINDS, 0)
    for e in episodes:
        traj = None
        for crash in e.get("crash_log", []):
            if crash["hit"] != "drone":
                counts[crash["hit"]] += 1
                continue
            traj = traj or load_traj(cell / f"traj_{e['seed']}.csv")
            _, failed = nearest_other(traj, crash["agent"], crash["t"])
            counts["failed drone" if failed else "survivor"] += 1
    successes = sum(e["success"] for e in episodes)
    return f"| {cell.name} | {successes}/{len(episodes)} | " + " | ".join(str(counts[k]) for k in KINDS) + " |"


def main():
    if len(sys.argv) != 2 or not Path(sys.argv[1]).is_dir():
        sys.exit(__doc__)
    cells = sorted(p.parent for p in Path(sys.argv[1]).glob("*/metrics.json"))
    if not cells:
        sys.exit(f"failure_crashes.py: no cell with metrics.json under {sys.argv[1]}")
    print("| cell | success | survivor crashes into: " + " | ".join(KINDS) + " |")
    print("|" + " --- |" * (len(KINDS) + 2))
    for cell in cells:
        print(cell_row(cell))


if __name__ == "__main__":
    main()
