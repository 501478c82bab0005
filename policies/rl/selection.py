#!/usr/bin/env python3
"""Choose a trained actor on selection seeds: fly every snapshot a run kept (OUT/actors/*.bin)
through `swarmsim eval` on the same episodes and apply one fixed rule.

    /usr/bin/python3 policies/rl/selection.py --exp experiments/street.yaml runs/rl/ddpg_street_s1
    # -> RUN/selection/seeds_500-507/<snapshot>/ (eval outputs), RUN/selection.csv, and the choice

The rule, fixed before any run was looked at (rl_baselines.md, session 31): most successes, then
the snapshot whose earliest first crash comes latest (an episode without a crash counts as never),
then the later snapshot. Successive snapshots swing from 0 to 7 of 8 successes, so a run's actor is
never simply its last one. The selection seeds (default 500-507) must not be the reported ones:
seeds 0-39 (Table 1 and the fresh seeds) are refused.
"""

from __future__ import annotations

import argparse
import csv
import glob
import json
import math
import os
import re
import subprocess

REPORTED_SEEDS = range(0, 40)
SNAPSHOT = re.compile(r"^(?P<kind>[a-z]+)_(?P<steps>\d+)\.bin$")


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("run", help="a trainer's run folder (its actors/ holds the snapshots)")
    p.add_argument("--exp", required=True, help="the experiment the run was trained on")
    p.add_argument("--seed", type=int, default=500, help="first selection seed")
    p.add_argument("--episodes", type=int, default=8)
    p.add_argument("--kinds", nargs="+", default=["actor", "average"], help="snapshot kinds to fly")
    p.add_argument("--from-steps", type=int, default=0, help="skip snapshots before this many agent-steps")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="experiment override")
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--cli", default=os.environ.get("SWARMSIM_CLI", "build/experiments/swarmsim"))
    return p.parse_args(argv)


def snapshots(run: str, kinds, from_steps: int) -> list[tuple[str, int, str]]:
    """(kind, agent-steps, path) of the run's kept actors, in training order."""
    found = []
    for path in glob.glob(os.path.join(run, "actors", "*.bin")):
        m = SNAPSHOT.match(os.path.basename(path))
        if m and m["kind"] in kinds and int(m["steps"]) >= from_steps:
            found.append((m["kind"], int(m["steps"]), path))
    return sorted(found, key=lambda s: (s[1], s[0]))


def summarise(out: str) -> dict:
    """Successes, earliest first crash (s; inf without one), time-outs, mean points reached per
    drone and mean speed of one eval folder."""
    with open(os.path.join(out, "metrics.json")) as f:
        m = json.load(f)
    episodes = m["episodes"]
    crashes = [e["crash_log"][0]["t"] for e in episodes if e["crash_log"]]
    points = []
    for e in episodes:
        last = {}
        with open(os.path.join(out, f"traj_{e['seed']}.csv")) as f:
            for row in csv.DictReader(f):
                last[row["agent"]] = int(row["waypoint"])
        points.append(sum(last.values()) / len(last))
    return {"success": sum(bool(e["success"]) for e in episodes), "episodes": len(episodes),
            "earliest_crash_s": min(crashes, default=math.inf),
            "timeouts": sum(not e["success"] and not e["crash_log"] for e in episodes),
            "points": sum(points) / len(points), "speed": m["summary"]["speed"]["mean"]}


def choose(rows: list[dict]) -> dict:
    """The rule: most successes, then the latest earliest first crash, then the later snapshot."""
    return max(rows, key=lambda r: (r["success"], r["earliest_crash_s"], r["agent_steps"]))


def fly(args, path: str, out: str) -> None:
    if os.path.exists(os.path.join(out, "metrics.json")):
        return  # flown before (the eval folder is the cache: delete it to fly again)
    cmd = [args.cli, "eval", args.exp, "--policy", "rl:" + path, "--episodes", str(args.episodes),
           "--seed", str(args.seed), "--threads", str(args.threads), "--out", out,
           *sum((["--set", s] for s in args.set), [])]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"{path}: swarmsim eval failed (exit {r.returncode}): {r.stderr.strip()}")


def main(argv=None) -> dict:
    args = parse_args(argv)
    chosen_seeds = range(args.seed, args.seed + args.episodes)
    if set(chosen_seeds) & set(REPORTED_SEEDS):
        raise SystemExit(f"--seed {args.seed} --episodes {args.episodes}: seeds 0-39 are the reported ones; "
                         "select on others (500-519 by convention)")
    found = snapshots(args.run, args.kinds, args.from_steps)
    if not found:
        raise SystemExit(f"{args.run}: no snapshots ({'/'.join(args.kinds)}_<agent-steps>.bin in actors/)")
    rows = []
    for k, (kind, steps, path) in enumerate(found):
        out = os.path.join(args.run, "selection", f"seeds_{args.seed}-{chosen_seeds[-1]}", f"{kind}_{steps}")
        fly(args, path, out)
        row = {"snapshot": f"{kind}_{steps}", "kind": kind, "agent_steps": steps, **summarise(out)}
        rows.append(row)
        crash = "none" if math.isinf(row["earliest_crash_s"]) else f"{row['earliest_crash_s']:.1f} s"
        print(f"[{k + 1}/{len(found)}] {row['snapshot']:>22}  {row['success']}/{row['episodes']}  "
              f"points/drone {row['points']:.2f}  V {row['speed']:.3f}  time-outs {row['timeouts']}  "
              f"earliest crash {crash}", flush=True)
    with open(os.path.join(args.run, "selection.csv"), "w", newline="") as f:  # for plotting against steps
        w = csv.DictWriter(f, list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    best = choose(rows)
    print(f"chosen on seeds {args.seed}-{args.seed + args.episodes - 1}: {best['snapshot']} "
          f"({best['success']}/{best['episodes']}): {os.path.join(args.run, 'actors', best['snapshot'] + '.bin')}")
    return best


if __name__ == "__main__":
    main()
