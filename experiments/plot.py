#!/usr/bin/python3
"""Draws the paper's figures from swarmsim outputs, as PNG.

usage: /usr/bin/python3 experiments/plot.py DIR... [--out FIGDIR] [--all] [--seed N] [--tails]
                                         [--against KEY [--by KEY]...]

DIR is a `swarmsim run/eval --out` folder or a `swarmsim sweep --out` folder. For every run folder
with trajectories (one per scene and policy unless --all) it writes
  <name>_trajectories.png     top view with obstacles and migration points (Figures 7 and 10); a
                              scene drawn per episode is the episode's own (scene_<seed>.yaml)
  <name>_distances.png        inter-agent distance, mean and range over time (Figures 8 and 11)
  <name>_obstacles_speed.png  distance to the nearest obstacle and speed over time (Figure 11)
and, where `swarmsim collect` wrote results.csv, table1.png: Table 1 as bars (Figure 12).

--tails also compares the run folders' distance distributions over every agent-step of every
episode: distance_tails.png (the share of agent-steps closer than d to the nearest drone and to the
nearest obstacle, log scale) and a table of their lower quantiles on stdout. d_min_uav and d_min_obs
are each episode's minimum, the extreme of that distribution; the tails show how the rest compares.

--against KEY (a dotted config key a sweep varies, e.g. fov.omega_deg; a vector such as wind.mean by its
length, a scene range such as random_street.width: [14, 20] at its middle, labelled 14-20) draws every
Table 1 metric
against that key, one line per scene and policy, from each run folder's metrics.json and
config.yaml: <key>_study.png, and prints the same means as a markdown table. --by KEY splits the
lines by another sweep axis too (as the cell's folder name spells it, e.g. base or failure.mode) or
by a config key; a study that varies two axes needs it, or its cells' episodes are pooled.
"""
import argparse
import json
import os
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import yaml  # noqa: E402

METRICS = [("d_min_obs", "d_min_obs (m)"), ("d_min_uav", "d_min_uav (m)"), ("d_g", "d_g (m)"),
           ("phi_order", "phi_order"), ("speed", "V (m/s)"), ("success", "success rate")]


def save_png(fig, out):
    """Writes the figure as swarmsim writes every file: to out.tmp, then renamed over out (its
    folder made if missing)."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(out.name + ".tmp")
    fig.savefig(tmp, dpi=110, format="png")
    plt.close(fig)
    with open(tmp, "rb") as f:
        os.fsync(f.fileno())
    os.replace(tmp, out)


def run_folders(root):
    """Folders holding config.yaml and at least one traj_<seed>.csv, in sweep order."""
    found = [p.parent for p in sorted(root.rglob("config.yaml")) if any(p.parent.glob("traj_*.csv"))]

    def order(folder):
        cell = folder / "cell.json"
        return (json.loads(cell.read_text())["index"] if cell.exists() else -1, str(folder))

    return sorted(found, key=order)


def load_run(folder, seed):
    config = yaml.safe_load((folder / "config.yaml").read_text())
    seeds = sorted(int(p.stem.split("_")[1]) for p in folder.glob("traj_*.csv"))
    chosen = seed if seed is not None else seeds[0]
    path = folder / f"traj_{chosen}.csv"
    if not path.exists():
        sys.exit(f"plot.py: {folder} has no trajectory for seed {chosen} (has {seeds})")
    # A scene drawn per episode: the episode's own forest or street, written beside its trajectory.
    drawn = folder / f"scene_{chosen}.yaml"
    if drawn.exists():
        config = dict(config, scene=yaml.safe_load(drawn.read_text()))
    return config, chosen, pd.read_csv(path)


def plot_trajectories(config, traj, title, out):
    scene = config["scene"]
    fig, ax = plt.subplots(figsize=(7, 7))
    for c in scene.get("cylinders") or []:
        ax.add_patch(plt.Circle((c["x"], c["y"]), c["radius"], color="0.55", zorder=1))
    for b in scene.get("boxes") or []:
        (x0, y0, _), (x1, y1, _) = b["min"], b["max"]
        ax.add_patch(plt.Rectangle((x0, y0), x1 - x0, y1 - y0, color="0.75", zorder=1))
    for agent, a in traj.groupby("agent"):
        line, = ax.plot(a["x"], a["y"], lw=1.2, zorder=3, label=f"drone {agent}")
        ax.plot(a["x"].iloc[0], a["y"].iloc[0], "o", color=line.get_color(), ms=4, zorder=4)
        crashed = a[a["crashed"] == 1]
        if len(crashed):
            ax.plot(crashed["x"].iloc[0], crashed["y"].iloc[0], "x", color="red", ms=9, mew=2, zorder=5)
    r_acc = scene.get("acceptance_radius", 3.0)
    for i, (x, y, _) in enumerate(scene.get("waypoints") or []):
        ax.add_patch(plt.Circle((x, y), r_acc, fill=False, ls="--", color="tab:red", zorder=2))
        ax.plot(x, y, "*", color="tab:red", ms=12, zorder=4)
        ax.annotate(f"P{i + 1}", (x, y), textcoords="offset points", xytext=(6, 6), color="tab:red")
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{title}: top view")
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    save_png(fig, out)


def flying(traj):
    """The rows of drones neither crashed nor failed (older files have no `failed` column)."""
    alive = traj["crashed"] == 0
    return traj[alive & (traj["failed"] == 0)] if "failed" in traj else traj[alive]


def tick_distances(traj):
    """(t, matrix of distances between the drones still flying) for every tick with two or more."""
    for t, tick in flying(traj).groupby("t"):
        p = tick[["x", "y", "z"]].to_numpy()
        if len(p) >= 2:
            yield t, np.linalg.norm(p[:, None, :] - p[None, :, :], axis=-1)


def pairwise_distances(traj):
    """Per tick: mean, min and max distance over all pairs of drones still flying."""
    rows = []
    for t, d in tick_distances(traj):
        pairs = d[np.triu_indices(len(d), 1)]
        rows.append((t, pairs.mean(), pairs.min(), pairs.max()))
    return pd.DataFrame(rows, columns=["t", "mean", "min", "max"])


def nearest_distances(folder):
    """Per episode of a run folder: each flying drone's distance to the nearest other drone and to
    the nearest obstacle at every tick (two lists of arrays, episodes without any left out)."""
    drones, obstacles = [], []
    for path in sorted(folder.glob("traj_*.csv")):
        traj = pd.read_csv(path)
        nearest = [np.where(np.eye(len(d), dtype=bool), np.inf, d).min(axis=1) for _, d in tick_distances(traj)]
        if nearest:
            drones.append(np.concatenate(nearest))
        d_obs = flying(traj)["d_obs"].dropna()
        if len(d_obs):
            obstacles.append(d_obs.to_numpy())
    return drones, obstacles


TAIL_QUANTILES = [0.1, 1, 5, 25, 50]  # percent


def plot_tails(folders, out):
    """distance_tails.png and a markdown table of lower quantiles, one row per run folder."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    right = [0.0, 0.0]  # m, the largest 90th percentile drawn per panel: the tails, not the far field
    header = " | ".join(f"p{q:g}" for q in TAIL_QUANTILES)
    print(f"| run | distance to | {header} | mean episode minimum |")
    print("| --- | --- |" + " --- |" * (len(TAIL_QUANTILES) + 1))
    for folder in folders:
        label = folder.resolve().name  # the name the user gave the run, e.g. eval_expert
        for k, (episodes, what) in enumerate(zip(nearest_distances(folder), ("drone", "obstacle"))):
            if not episodes:
                continue
            x = np.sort(np.concatenate(episodes))
            ax = axes[k]
            right[k] = max(right[k], np.percentile(x, 90))
            ax.semilogy(x, np.arange(1, len(x) + 1) / len(x), lw=1.3, label=label)
            q = " | ".join(f"{v:.3f}" for v in np.percentile(x, TAIL_QUANTILES))
            print(f"| {label} | {what} | {q} | {np.mean([e.min() for e in episodes]):.3f} |")
    for ax, what, r in zip(axes, ("nearest drone", "nearest obstacle"), right):
        if r > 0:
            ax.set_xlim(0, r)
        ax.set_xlabel(f"distance to the {what} (m)")
        ax.set_ylabel("share of agent-steps closer")
        ax.set_ylim(1e-4, 1)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    fig.suptitle("Lower tails of the distance distributions (every agent-step of every episode)")
    fig.tight_layout()
    save_png(fig, out)


def plot_distances(traj, title, out):
    d = pairwise_distances(traj)
    fig, ax = plt.subplots(figsize=(8, 4))
    ax.fill_between(d["t"], d["min"], d["max"], alpha=0.3, label="range (min–max)")
    ax.plot(d["t"], d["mean"], lw=1.5, label="mean")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("inter-agent distance (m)")
    ax.set_title(f"{title}: inter-agent distance")
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    save_png(fig, out)


def plot_obstacles_speed(traj, title, out):
    traj = traj.assign(speed=np.sqrt(traj["vx"] ** 2 + traj["vy"] ** 2 + traj["vz"] ** 2))
    per_t = traj.groupby("t")
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    obs = per_t["d_obs"].agg(["min", "mean", "max"])
    if obs["mean"].notna().any():
        top.fill_between(obs.index, obs["min"], obs["max"], alpha=0.3, label="range over drones")
        top.plot(obs.index, obs["mean"], lw=1.5, label="mean")
        top.legend()
    else:
        top.text(0.5, 0.5, "no obstacles in this scene", ha="center", va="center", transform=top.transAxes)
    top.set_ylabel("obstacle distance (m)")
    top.set_title(f"{title}: obstacle distance and speed")
    top.grid(alpha=0.3)
    speed = per_t["speed"].agg(["min", "mean", "max"])
    bottom.fill_between(speed.index, speed["min"], speed["max"], alpha=0.3, label="range over drones")
    bottom.plot(speed.index, speed["mean"], lw=1.5, label="mean")
    bottom.set_xlabel("t (s)")
    bottom.set_ylabel("speed (m/s)")
    bottom.legend()
    bottom.grid(alpha=0.3)
    fig.tight_layout()
    save_png(fig, out)


def plot_table(csv, out):
    df = pd.read_csv(csv)
    scenes = list(dict.fromkeys(df["scene"]))
    methods = list(dict.fromkeys(df["policy"]))
    fig, axes = plt.subplots(1, len(METRICS), figsize=(3.2 * len(METRICS), 3.8))
    width = 0.8 / len(methods)
    for ax, (key, label) in zip(axes, METRICS):
        for j, method in enumerate(methods):
            # Population std, as in results.md (engine::mean_std).
            values = [df[(df["scene"] == s) & (df["policy"] == method)][key].dropna().astype(float) for s in scenes]
            means = [v.mean() if len(v) else np.nan for v in values]
            stds = [v.std(ddof=0) if len(v) else 0.0 for v in values]
            x = np.arange(len(scenes)) + (j - (len(methods) - 1) / 2) * width
            ax.bar(x, means, width, yerr=stds, capsize=3, label=method)
        ax.set_xticks(np.arange(len(scenes)), scenes)
        ax.set_title(label)
        ax.grid(axis="y", alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle("Table 1: mean ± std over episodes")
    fig.tight_layout()
    save_png(fig, out)


def config_value(config, key):
    value = config
    for part in key.split("."):
        if not isinstance(value, dict) or part not in value:
            return None
        value = value[part]
    return value


def policy_label(policy):
    """student:runs/x/student.weights -> student (the weights differ per cell of a study)."""
    return policy.split(":")[0]


def cell_axes(folder):
    """A sweep cell's axes as its folder name spells them: {"base": "forest", "failure.count": "1"}."""
    cell = folder / "cell.json"
    if not cell.exists():
        return {}
    cell = json.loads(cell.read_text())
    # The name is key-value parts in the order of the keys; values are the short forms (paths -> stems).
    return {key: part[len(key) + 1:] for (key, _), part in zip(cell["keys"], cell["name"].split("__"))}


class Span(float):
    """A range [lo, hi] of a scene distribution as an axis point: its middle, spelled lo-hi."""

    def __new__(cls, lo, hi):
        span = super().__new__(cls, (lo + hi) / 2)
        span.text = f"{lo:g}-{hi:g}"
        return span

    def __format__(self, spec):
        return self.text

    # Equal only to the same range: a fixed 17 and the range 14-20 are two points, not one.
    def __eq__(self, other):
        return isinstance(other, Span) and self.text == other.text

    def __hash__(self):
        return hash(self.text)


def axis_value(value, key, path):
    """A study axis as one number: a scalar as it is, a range [lo, hi] (two numbers; swarmsim's
    vectors have three) at its middle, a vector (wind.mean) as its length."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return float(value)
    if isinstance(value, list) and value and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
        return Span(*value) if len(value) == 2 else float(np.linalg.norm(value))
    sys.exit(f"plot.py: {path}: '{key}' is {value!r}, not a number, a range or a vector of numbers")


def study_rows(roots, key, by=()):
    """(scene, policy, *by values, value) -> the episodes of every run folder with metrics.json under
    roots. A `by` key is a sweep axis of the cell (as its folder name spells it) or a config key."""
    rows, policies = {}, {}
    for root in roots:
        for metrics in sorted(root.rglob("metrics.json")):
            config_path = metrics.parent / "config.yaml"
            if not config_path.exists():
                continue
            config = yaml.safe_load(config_path.read_text())
            axes = cell_axes(metrics.parent)
            value = config_value(config, key)
            if value is None:
                sys.exit(f"plot.py: {config_path} has no key '{key}'")
            split = []
            for k in by:
                v = axes.get(k, config_value(config, k))
                if v is None:
                    sys.exit(f"plot.py: {config_path} has no key '{k}' and its cell no axis '{k}'")
                split.append(str(v))
            group = (config["scene"]["name"], policy_label(config["policy"]), *split,
                     axis_value(value, key, config_path))
            # One point pools the cells of one policy; two students' episodes must not be averaged.
            first = policies.setdefault(group, (config["policy"], config_path))
            if first[0] != config["policy"]:
                sys.exit(f"plot.py: {first[1]} ({first[0]}) and {config_path} ({config['policy']}) would be "
                         f"one point of '{key}'; split them with --by policy")
            rows.setdefault(group, []).extend(json.loads(metrics.read_text())["episodes"])
    return rows


def plot_against(roots, key, out, by=()):
    rows = study_rows(roots, key, by)
    if not rows:
        sys.exit(f"plot.py: no metrics.json under {', '.join(map(str, roots))}")
    lines = sorted({group[:-1] for group in rows})
    legend_rows = (len(lines) + 3) // 4
    fig, axes = plt.subplots(1, len(METRICS), figsize=(3.2 * len(METRICS), 3.6 + 0.2 * legend_rows))
    columns = ["scene", "policy", *by, key] + [label for _, label in METRICS] + ["episodes"]
    print("| " + " | ".join(columns) + " |")
    print("|" + " --- |" * len(columns))
    # Past ten lines the default colour cycle repeats; tab20 keeps twenty apart.
    colours = plt.cm.tab20.colors if len(lines) > 10 else plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for n, line in enumerate(lines):
        colour = colours[n % len(colours)]
        values = sorted(group[-1] for group in rows if group[:-1] == line)
        stats = {}
        for v in values:
            episodes = rows[(*line, v)]
            cells = []
            for metric, _ in METRICS:
                x = np.array([float(e[metric]) for e in episodes if e[metric] is not None], dtype=float)
                stats.setdefault(metric, []).append((x.mean(), x.std()) if len(x) else (np.nan, 0.0))
                cells.append(f"{x.mean():.3f} ± {x.std():.3f}" if len(x) else "—")
            print("| " + " | ".join(line) + f" | {v:g} | " + " | ".join(cells) + f" | {len(episodes)} |")
        for ax, (metric, label) in zip(axes, METRICS):
            mean, std = np.array(stats[metric]).T
            if np.all(np.isnan(mean)):
                continue
            ax.errorbar(values, mean, yerr=std, marker="o", capsize=3, color=colour, label=" / ".join(line))
    xs = sorted({group[-1] for group in rows})
    for ax, (_, label) in zip(axes, METRICS):
        ax.set_title(label)
        ax.set_xlabel(key)
        ax.grid(alpha=0.3)
        if len(xs) <= 8:
            ax.set_xticks(xs, [f"{x:g}" for x in xs])
    # One legend for the figure: a panel may lack some lines (d_min_obs has none in the street).
    handles = {}
    for ax in axes:
        for handle, name in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(name, handle)
    fig.legend(handles.values(), handles.keys(), loc="lower center", ncol=min(len(handles), 4), fontsize=7)
    fig.suptitle(f"Table 1 metrics against {key}: mean ± std over episodes")
    fig.tight_layout(rect=(0, (0.2 * legend_rows + 0.15) / (3.6 + 0.2 * legend_rows), 1, 1))
    save_png(fig, out)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("dirs", nargs="+", type=Path)
    parser.add_argument("--out", type=Path, help="folder for the PNGs (default: DIR/figures)")
    parser.add_argument("--all", action="store_true", help="every run folder, not one per scene and policy")
    parser.add_argument("--seed", type=int, help="the episode to draw (default: each folder's first)")
    parser.add_argument("--tails", action="store_true", help="also compare every run folder's distance tails")
    parser.add_argument("--against", metavar="KEY", help="draw the metrics against this config key (a sweep axis)")
    parser.add_argument("--by", metavar="KEY", action="append", default=[],
                        help="with --against: one line per value of this sweep axis or config key too (repeatable)")
    args = parser.parse_args()
    if args.by and not args.against:
        parser.error("--by splits the lines of --against")
    written, tail_folders = [], []
    if args.against:
        out = args.out or args.dirs[0] / "figures"
        out.mkdir(parents=True, exist_ok=True)
        path = out / f"{args.against.split('.')[0]}_study.png"
        plot_against(args.dirs, args.against, path, args.by)
        print(path)
        return
    for root in args.dirs:
        if not root.is_dir():
            sys.exit(f"plot.py: {root} is not a folder")
        out = args.out or root / "figures"
        out.mkdir(parents=True, exist_ok=True)
        shown = set()
        for folder in run_folders(root):
            tail_folders.append(folder)
            config, seed, traj = load_run(folder, args.seed)
            group = (config["scene"]["name"], config["policy"])
            if group in shown and not args.all:
                continue
            shown.add(group)
            name = folder.resolve().name
            title = f"{group[0]} / {group[1]} (seed {seed})"
            for suffix, draw in (("trajectories", lambda o: plot_trajectories(config, traj, title, o)),
                                 ("distances", lambda o: plot_distances(traj, title, o)),
                                 ("obstacles_speed", lambda o: plot_obstacles_speed(traj, title, o))):
                path = out / f"{name}_{suffix}.png"
                draw(path)
                written.append(path)
        if (root / "results.csv").exists():
            path = out / "table1.png"
            plot_table(root / "results.csv", path)
            written.append(path)
    if not written:
        sys.exit("plot.py: nothing to draw (no traj_*.csv and no results.csv under the given folders)")
    if args.tails and tail_folders:
        path = (args.out or args.dirs[0] / "figures") / "distance_tails.png"
        plot_tails(tail_folders, path)
        written.append(path)
    for path in written:
        print(path)


if __name__ == "__main__":
    main()
