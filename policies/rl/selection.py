#!/usr/bin/env python3
"""Choose a trained actor on selection seeds: fly every snapshot a run kept (OUT/actors/*.bin)
through `swarmsim eval` on the same episodes and apply one fixed rule.

    /usr/bin/python3 policies/rl/selection.py --exp experiments/street.yaml runs/rl/ddpg_street_s1
    # -> RUN/selection/seeds_A-B/<snapshot>/ (eval outputs), RUN/selection.csv, and the choice

The rule (rl_baselines.md, sessions 31 and 34): every snapshot flies seeds 500-507; the
--finalists best of them by (most successes, then the latest earliest first crash, then the later
snapshot) also fly seeds 508-519, and the same order over all 20 episodes chooses. Successive
snapshots swing from 0 to 7 of 8 successes, so a run's actor is never simply its last one, and 8
episodes do not separate 8/8 from 6/8. The selection seeds must not be the reported ones: seeds
0-39 (Table 1 and the fresh seeds) are refused.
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
    p.add_argument("--episodes", type=int, default=8, help="episodes every snapshot flies")
    p.add_argument("--finalists", type=int, default=3, help="best snapshots that fly on (0: choose on the first round)")
    p.add_argument("--final-episodes", type=int, default=20, help="episodes a finalist flies in all")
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


def summarise(outs: list[str]) -> dict:
    """Successes, earliest first crash (s; inf without one), time-outs, mean points reached per
    drone and mean speed over the episodes of these eval folders."""
    episodes, points = [], []
    for out in outs:
        with open(os.path.join(out, "metrics.json")) as f:
            flown = json.load(f)["episodes"]
        episodes += flown
        for e in flown:
            last = {}
            with open(os.path.join(out, f"traj_{e['seed']}.csv")) as f:
                for row in csv.DictReader(f):
                    last[row["agent"]] = int(row["waypoint"])
            points.append(sum(last.values()) / len(last))
    crashes = [e["crash_log"][0]["t"] for e in episodes if e["crash_log"]]
    return {"success": sum(bool(e["success"]) for e in episodes), "episodes": len(episodes),
            "earliest_crash_s": min(crashes, default=math.inf),
            "timeouts": sum(not e["success"] and not e["crash_log"] for e in episodes),
            "points": sum(points) / len(points), "speed": sum(e["speed"] for e in episodes) / len(episodes)}


def rank(row: dict) -> tuple:
    """The rule's order: most successes, then the latest earliest first crash, then the later snapshot."""
    return row["success"], row["earliest_crash_s"], row["agent_steps"]


def choose(rows: list[dict]) -> dict:
    return max(rows, key=rank)


def fly(args, path: str, first: int, count: int) -> str:
    """The eval folder of `path` on seeds first .. first + count - 1, flown unless it exists (the
    folders are the cache: delete one to fly it again)."""
    out = os.path.join(args.run, "selection", f"seeds_{first}-{first + count - 1}",
                       os.path.basename(path)[:-len(".bin")])
    if os.path.exists(os.path.join(out, "metrics.json")):
        return out
    cmd = [args.cli, "eval", args.exp, "--policy", "rl:" + path, "--episodes", str(count),
           "--seed", str(first), "--threads", str(args.threads), "--out", out,
           *sum((["--set", s] for s in args.set), [])]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"{path}: swarmsim eval failed (exit {r.returncode}): {r.stderr.strip()}")
    return out


def line(row: dict) -> str:
    crash = "none" if math.isinf(row["earliest_crash_s"]) else f"{row['earliest_crash_s']:.1f} s"
    return (f"{row['snapshot']:>22}  {row['success']}/{row['episodes']}  points/drone {row['points']:.2f}  "
            f"V {row['speed']:.3f}  time-outs {row['timeouts']}  earliest crash {crash}")


def main(argv=None) -> dict:
    args = parse_args(argv)
    last = args.seed + max(args.episodes, args.final_episodes if args.finalists else 0) - 1
    if set(range(args.seed, last + 1)) & set(REPORTED_SEEDS):
        raise SystemExit(f"--seed {args.seed}: seeds 0-39 are the reported ones; select on others (500-519 by convention)")
    found = snapshots(args.run, args.kinds, args.from_steps)
    if not found:
        raise SystemExit(f"{args.run}: no snapshots ({'/'.join(args.kinds)}_<agent-steps>.bin in actors/)")
    rows, paths = [], {}
    for k, (kind, steps, path) in enumerate(found):
        row = {"snapshot": f"{kind}_{steps}", "kind": kind, "agent_steps": steps,
               **summarise([fly(args, path, args.seed, args.episodes)])}
        rows.append(row)
        paths[row["snapshot"]] = path
        print(f"[{k + 1}/{len(found)}] {line(row)}", flush=True)
    pool = rows
    if args.finalists and args.final_episodes > args.episodes:
        more = args.final_episodes - args.episodes
        pool = []
        for row in sorted(rows, key=rank, reverse=True)[:args.finalists]:
            outs = [fly(args, paths[row["snapshot"]], s, n)
                    for s, n in ((args.seed, args.episodes), (args.seed + args.episodes, more))]
            final = {**row, **summarise(outs)}
            row.update({f"final_{key}": final[key] for key in ("success", "episodes", "earliest_crash_s")})
            pool.append(final)
            print(f"[finalist] {line(final)}", flush=True)
    with open(os.path.join(args.run, "selection.csv"), "w", newline="") as f:  # for plotting against steps
        fields = list(dict.fromkeys(key for row in rows for key in row))
        w = csv.DictWriter(f, fields)
        w.writeheader()
        w.writerows(rows)
    best = choose(pool)
    print(f"chosen on seeds {args.seed}-{args.seed + best['episodes'] - 1}: {best['snapshot']} "
          f"({best['success']}/{best['episodes']}): {paths[best['snapshot']]}")
    return best


if __name__ == "__main__":
    main()
