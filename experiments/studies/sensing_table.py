#!/usr/bin/python3
"""The sensing study's table and figure (issue 29): success and d_min_uav against each
perturbation's strength, one line per scene and policy.

usage: /usr/bin/python3 experiments/studies/sensing_table.py runs/sensing [--out experiments/results]

runs/sensing holds one sweep's out folder per perturbation (the commands in the headers of
experiments/studies/sensing/*.yaml). A folder's perturbation is the axis of its cells that is not
`base` or `policy`; finished cells only. Prints one markdown table per perturbation (success and
mean d_min_uav per level) and writes sensing_study.png: per perturbation, success and d_min_uav.
"""
import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
from plot import save_png, study_rows  # noqa: E402  (experiments/plot.py; selects Agg)
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def perturbation(study):
    """The axis a study folder varies besides base and policy, from its cells' cell.json."""
    for cell in sorted(study.glob("*/cell.json")):
        keys = [k for k, _ in json.loads(cell.read_text())["keys"] if k not in ("base", "policy")]
        if len(keys) == 1:
            return keys[0]
        sys.exit(f"sensing_table.py: {cell}: expected one axis besides base and policy, found {keys}")
    return None


def study_lines(study, key):
    """(base, policy) -> [(level, episodes)] sorted by level."""
    lines = {}
    for (_, policy, base, level), episodes in study_rows([study], key, by=("base",)).items():
        lines.setdefault((base, policy), []).append((level, episodes))
    return {line: sorted(points) for line, points in sorted(lines.items())}


def success(episodes):
    return sum(bool(e["success"]) for e in episodes)


def mean_uav(episodes):
    values = [e["d_min_uav"] for e in episodes if e["d_min_uav"] is not None]
    return float(np.mean(values)) if values else float("nan")


def markdown(key, lines):
    levels = sorted({level for points in lines.values() for level, _ in points})
    out = [f"| {key}: success (d_min_uav) | " + " | ".join(f"{v:g}" for v in levels) + " |",
           "|" + " --- |" * (len(levels) + 1)]
    for (base, policy), points in lines.items():
        at = dict(points)
        cells = [f"{success(at[v])}/{len(at[v])} ({mean_uav(at[v]):.3f})" if v in at else "—" for v in levels]
        out.append(f"| {base} {policy} | " + " | ".join(cells) + " |")
    return "\n".join(out)


def line_colours(studies):
    """(base, policy) -> one colour for every panel, so that a line keeps its legend's colour in
    a panel where other lines are missing (the expert flies only some perturbations)."""
    lines = sorted({line for _, lines in studies for line in lines})
    return {line: f"C{k % 10}" for k, line in enumerate(lines)}


def plot(studies, out):
    cols = 3
    rows = (len(studies) + cols - 1) // cols
    fig, axes = plt.subplots(rows, 2 * cols, figsize=(6.0 * cols, 2.8 * rows), squeeze=False)
    handles = {}
    colours = line_colours(studies)
    for n, (key, lines) in enumerate(studies):
        ax_s, ax_d = axes[n // cols][2 * (n % cols)], axes[n // cols][2 * (n % cols) + 1]
        for line, points in lines.items():
            levels = [v for v, _ in points]
            label = f"{line[0]} / {line[1]}"
            h, = ax_s.plot(levels, [success(e) / len(e) for _, e in points], marker="o", color=colours[line], label=label)
            ax_d.plot(levels, [mean_uav(e) for _, e in points], marker="o", color=colours[line])
            handles.setdefault(label, h)
        ax_s.set_title(f"{key}: success", fontsize=9)
        ax_d.set_title(f"{key}: d_min_uav (m)", fontsize=9)
        ax_s.set_ylim(-0.05, 1.05)
        for ax in (ax_s, ax_d):
            ax.grid(alpha=0.3)
            ax.tick_params(labelsize=7)
    for n in range(len(studies), rows * cols):
        axes[n // cols][2 * (n % cols)].axis("off")
        axes[n // cols][2 * (n % cols) + 1].axis("off")
    fig.legend(handles.values(), handles.keys(), loc="lower center", ncol=min(len(handles), 5), fontsize=8)
    counts = sorted({len(e) for _, lines in studies for points in lines.values() for _, e in points})
    each = f"{counts[0]}" if len(counts) == 1 else f"{counts[0]}-{counts[-1]}"
    fig.suptitle(f"Sensing study: success and mean d_min_uav against each perturbation's strength ({each} episodes a point)")
    fig.tight_layout(rect=(0, 0.06, 1, 0.97))
    save_png(fig, out)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("root", type=Path)
    parser.add_argument("--out", type=Path, help="folder for sensing_study.png (default: ROOT)")
    args = parser.parse_args()
    studies = []
    for study in sorted(p for p in args.root.iterdir() if p.is_dir()):
        key = perturbation(study)
        if key is None or not (lines := study_lines(study, key)):
            continue
        studies.append((key, lines))
        print(f"{study.name}:\n\n{markdown(key, lines)}\n")
    if not studies:
        sys.exit(f"sensing_table.py: no finished study cells under {args.root}")
    plot(studies, (args.out or args.root) / "sensing_study.png")


if __name__ == "__main__":
    main()
