#!/usr/bin/python3
"""The scale study's table and figure (issue 29): per scene and policy, against the number of drones,
success, the Table 1 means and collisions per drone-minute.

usage: /usr/bin/python3 experiments/studies/scale_table.py runs/scale [--out experiments/results]

Reads every cell's metrics.json and config.yaml under the folder (finished cells only; a cell flown
in chunks of seeds, in folders of their own, makes one row). The swarm
size is the scene's number of starts; the scene's family is its name before the size (forest_20 ->
forest). Collisions per drone-minute = crashes / (drones * simulated minutes), over every episode
of the cell (an episode ends at its first crash). Wall time per agent-step is `swarmsim bench`'s
(the episodes of a cell fly in lockstep, so their own wall times overlap).
"""
import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from plot import policy_label, save_png  # noqa: E402  (experiments/plot.py; selects Agg)
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402

MEANS = ["d_min_obs", "d_min_uav", "d_g", "phi_order", "speed"]
PANELS = [("success", "success"), ("d_min_uav", "d_min_uav (m)"), ("d_min_obs", "d_min_obs (m)"),
          ("phi_order", "phi_order"), ("speed", "V (m/s)"), ("collisions", "collisions per drone-minute")]


def seed_span(seeds):
    """'0-19', or '0-3, 8' for seeds that are not one run; '—' when the cells do not say."""
    seeds = sorted(set(seeds))
    if not seeds:
        return "—"
    runs, start = [], seeds[0]
    for a, b in zip(seeds, seeds[1:] + [None]):
        if b != a + 1:
            runs.append(str(start) if start == a else f"{start}-{a}")
            start = b
    return ", ".join(runs)


def row_of(config, episodes):
    """One (scene family, policy, size) as {family, policy, drones, seeds, episodes, success, means...,
    collisions}."""
    drones = len(config["scene"]["starts"])
    sim_s = sum(e["sim_time_s"] for e in episodes)
    row = {"family": config["scene"]["name"].rsplit("_", 1)[0], "policy": policy_label(config["policy"]),
           "drones": drones, "seeds": seed_span(e["seed"] for e in episodes if "seed" in e),
           "episodes": len(episodes), "success": sum(bool(e["success"]) for e in episodes),
           "collisions": sum(e["crashes"] for e in episodes) / (drones * sim_s / 60.0)}
    for m in MEANS:
        values = [e[m] for e in episodes if e[m] is not None]
        row[m] = float(np.mean(values)) if values else None
    return row


def rows_of(root):
    """Every finished cell under root; cells of one scene, policy and size (an eval run in chunks of
    seeds) are one row, and must differ in nothing but `seed` and `episodes`."""
    groups = {}
    for m in sorted(Path(root).rglob("metrics.json")):
        if not (m.parent / "config.yaml").exists():
            continue
        config = yaml.safe_load((m.parent / "config.yaml").read_text())
        episodes = json.loads(m.read_text())["episodes"]
        same = {k: v for k, v in config.items() if k not in ("seed", "episodes")}
        key = (config["scene"]["name"], policy_label(config["policy"]))
        if key in groups and groups[key][0] != same:
            sys.exit(f"scale_table.py: {m.parent} and {groups[key][2]} fly {key[0]} with {key[1]} "
                     "under different configs; give them separate folders")
        groups.setdefault(key, (same, [], m.parent))[1].extend(episodes)
    rows = [row_of(same, episodes) for same, episodes, _ in groups.values()]
    return sorted(rows, key=lambda r: (r["family"], r["policy"], r["drones"]))


def markdown(rows):
    head = ["scene", "policy", "drones", "seeds", "success", *MEANS, "collisions / drone-min"]
    lines = ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    for r in rows:
        means = ["—" if r[m] is None else f"{r[m]:.3f}" for m in MEANS]
        lines.append(f"| {r['family']} | {r['policy']} | {r['drones']} | {r['seeds']} | {r['success']}/{r['episodes']} | "
                     + " | ".join(means) + f" | {r['collisions']:.4f} |")
    return "\n".join(lines)


def plot(rows, out):
    fig, axes = plt.subplots(1, len(PANELS), figsize=(3.2 * len(PANELS), 3.8))
    for line in sorted({(r["family"], r["policy"]) for r in rows}):
        mine = [r for r in rows if (r["family"], r["policy"]) == line]
        n = [r["drones"] for r in mine]
        for ax, (key, _) in zip(axes, PANELS):
            y = [r[key] / r["episodes"] if key == "success" else r[key] for r in mine]
            ax.plot(n, [np.nan if v is None else v for v in y], "o-" if line[1] == "expert" else "s--",
                    label=" ".join(line))
    sizes = sorted({r["drones"] for r in rows})
    for ax, (_, label) in zip(axes, PANELS):
        ax.set_xscale("log")
        ax.set_xticks(sizes, [str(v) for v in sizes])
        ax.minorticks_off()
        ax.set_xlabel("drones")
        ax.set_title(label, fontsize=10)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=4, fontsize=8)
    fig.tight_layout(rect=(0, 0.1, 1, 1))
    save_png(fig, out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("folder")
    ap.add_argument("--out", help="folder for scale_study.png (default: the study folder)")
    a = ap.parse_args()
    rows = rows_of(a.folder)
    if not rows:
        sys.exit(f"scale_table.py: no finished cell (metrics.json and config.yaml) under {a.folder}")
    print(markdown(rows))
    out = Path(a.out or a.folder) / "scale_study.png"
    plot(rows, out)
    print(f"wrote {out}", file=sys.stderr)


if __name__ == "__main__":
    main()
