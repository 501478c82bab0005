#!/usr/bin/env python3
"""Learning curves of the RL baselines, one figure per scene: mean episode return and success
(over the last 20 episodes of each report) against agent-steps, one line per run, and the mean
episode length (s), estimated as agent-steps per finished episode / drones * 0.1 s over 100k agent-steps
(every episode ends by success, crash or t_max, so longer means flying on for longer). Where a run
folder holds a selection.csv (policies/rl/selection.py), the success panel also marks each
snapshot's success on the selection seeds (o: the actor, x: its moving average). Where it holds a
stages.json with more than one stage (a curriculum, common.training_stages), a dotted line marks
where each later stage began.

    /usr/bin/python3 policies/rl/plot_curves.py --scene street runs/rl/*_street_s*
        --out experiments/results/rl_street.png

A run folder is named ALGO_SCENE_sSEED (its curve.csv is what the trainers write).
"""

import argparse
import collections
import csv
import json
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

WINDOW = 100_000  # agent-steps over which the episode length is estimated
COLOURS = {"ppo": "tab:blue", "sac": "tab:orange", "ddpg": "tab:green", "td3": "tab:red"}
STYLES = ["-", "--", ":", "-."]  # runs of one algorithm (seeds, settings) share its colour


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("runs", nargs="+", help="run folders holding curve.csv")
    p.add_argument("--scene", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--drones", type=int, default=5)
    args = p.parse_args()
    fig, (ax_r, ax_s, ax_l) = plt.subplots(1, 3, figsize=(16, 4))
    runs_of = collections.Counter()
    for run in sorted(args.runs):
        path = os.path.join(run, "curve.csv")
        if not os.path.exists(path):
            continue
        with open(path) as f:
            rows = [r for r in csv.DictReader(f) if r["return"] != "nan"]
        if not rows:
            continue
        label = os.path.basename(run.rstrip("/"))
        algorithm = label.split("_")[0]
        colour = COLOURS.get(algorithm)
        style = dict(color=colour, linestyle=STYLES[runs_of[algorithm] % len(STYLES)])
        runs_of[algorithm] += 1
        x = [int(r["agent_steps"]) for r in rows]
        ax_r.plot(x, [float(r["return"]) for r in rows], label=label, **style)
        ax_s.plot(x, [float(r["success"]) for r in rows], label=label, **style)
        ep = [int(r["episodes"]) for r in rows]
        lx, ly, j = [], [], 0
        for k in range(len(rows)):
            while x[k] - x[j + 1] >= WINDOW if j + 1 < k else False:
                j += 1
            if x[k] - x[j] >= WINDOW and ep[k] > ep[j]:
                lx.append(x[k])
                ly.append((x[k] - x[j]) / (ep[k] - ep[j]) / args.drones * 0.1)
        ax_l.plot(lx, ly, label=label, **style)
        stages = os.path.join(run, "stages.json")
        if os.path.exists(stages):
            with open(stages) as f:
                for stage in json.load(f)[1:]:
                    for ax in (ax_r, ax_s, ax_l):
                        ax.axvline(stage["from_agent_steps"], color=colour, linestyle=":", linewidth=1)
        selected = os.path.join(run, "selection.csv")
        if os.path.exists(selected):
            with open(selected) as f:
                flown = list(csv.DictReader(f))
            for kind, marker in (("actor", "o"), ("average", "x")):
                pts = [(int(r["agent_steps"]), int(r["success"]) / int(r["episodes"])) for r in flown if r["kind"] == kind]
                if pts:
                    ax_s.scatter(*zip(*pts), marker=marker, color=colour, s=18, alpha=0.7,
                                 label=f"{label}, {kind} on selection seeds")
    ax_r.set(xlabel="agent-steps", ylabel="episode return (mean over drones, last 20 episodes)",
             title=f"{args.scene}: return")
    ax_s.set(xlabel="agent-steps", ylabel="episode success (last 20 episodes)", title=f"{args.scene}: success",
             ylim=(-0.05, 1.05))
    ax_l.set(xlabel="agent-steps", ylabel="mean episode length (s)", title=f"{args.scene}: time flown")
    for ax in (ax_r, ax_s, ax_l):
        ax.grid(alpha=0.3)
    ax_s.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
