#!/usr/bin/env python3
"""Writes the scale study's experiments (experiments/studies/scale/{forest,street}_N.yaml).

Each is experiments/{forest,street}.yaml with its scene inline. N = 5 is the paper's scene itself
(only its name changes), so those cells are Table 1's. Larger swarms fly a scene widened for them:
- the formation: rows of up to 10 drones 2.5 m apart (d_ref), alternate drones 1 m ahead as in
  the paper's zigzag, rows 4 m apart;
- the forest: the paper's 7 m x 10 m cylinder grid, extended by columns east and west so that it
  reaches at least as far beyond the formation as the paper's does beyond five drones (14.5 m);
- the street: the buildings west and east of the main street moved apart by the formation's
  extra width (the cross street keeps its place relative to the east side);
- the waypoints: moved with the formation's centre; r_acc = max(3 m, half the formation width),
  since every drone has to pass within r_acc of every point;
- the widened forests' expert (FOREST_TEACHER) separates only from drones not flying back at it
  (with the default, a group turning back at the far point pulled a drone still short of it home),
  and migrates at 1.5 m/s, |v_x|, |v_y| <= 1.8 m/s instead of 2.05 and 2.5 (at the paper's speeds
  ten and twenty drones crowding a tree gap or a waypoint collided in 1-3 episodes of 20).
  /usr/bin/python3 experiments/studies/make_scale.py           # rewrites the files, deterministic
  /usr/bin/python3 experiments/studies/make_scale.py --check   # fails if a file differs (ctest)
"""
import argparse
import copy
import math
import pathlib
import sys

import yaml

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent.parent
SIZES = [5, 10, 20, 50, 100]
SPACING, ROW_GAP, PER_ROW = 2.5, 4.0, 10
# Chosen on validation seeds: the separation keys on forest_10's 500-527 (session 23), the speeds on
# forest_20's 500-519 (session 41); experiments/results/robustness.md.
FOREST_TEACHER = {"separation_same_way": True, "separation_away_speed": 0.5, "v_ref": 1.5, "v_max": 1.8}


def formation(n, centre_x, front_y, z):
    """Rows of up to PER_ROW drones centred on centre_x, the first row's rear at front_y."""
    starts = []
    for k in range(n):
        row, col = divmod(k, PER_ROW)
        in_row = min(PER_ROW, n - row * PER_ROW)
        x = centre_x + (col - (in_row - 1) / 2) * SPACING
        y = front_y - row * ROW_GAP + (1.0 if col % 2 else 0.0)
        starts.append([round(x, 3), round(y, 3), z])
    return starts


def width(n):
    return (min(n, PER_ROW) - 1) * SPACING


def forest(base, n):
    s = copy.deepcopy(base)
    half = width(n) / 2
    s["starts"] = formation(n, 21.0, -2.0, 3.0)
    xs = sorted({c["x"] for c in base["cylinders"]})
    ys = sorted({c["y"] for c in base["cylinders"]})
    margin = 14.5  # the paper's: x = 3.5 .. 38.5 around drones at 17 .. 25, 4 m wide
    lo, hi = 21.0 - half - margin, 21.0 + half + margin
    first, step = xs[0], xs[1] - xs[0]
    k0 = math.floor((lo - first) / step)
    k1 = math.ceil((hi - first) / step)
    cols = [first + k * step for k in range(min(k0, 0), max(k1, len(xs) - 1) + 1)]
    proto = base["cylinders"][0]
    s["cylinders"] = [dict(proto, x=x, y=y) for y in ys for x in cols]
    return s


def street(base, n):
    s = copy.deepcopy(base)
    extra = max(0.0, width(n) - 5.0)  # the paper's five span 5 m
    s["starts"] = formation(n, 0.0, 0.0, 5.0)
    for b in s["boxes"]:
        side = -1 if b["max"][0] <= 0 else 1
        b["min"][0] += side * extra / 2
        b["max"][0] += side * extra / 2
    s["waypoints"] = [[w[0] + (extra / 2 if w[0] > 8 else 0.0), w[1], w[2]] for w in base["waypoints"]]
    return s


def scaled(scene, base, n, widen):
    """The paper's scene for five drones, else widened for n, with r_acc = half the formation width."""
    if n == 5:
        s = copy.deepcopy(base)
    else:
        s = widen(base, n)
        s["acceptance_radius"] = max(3.0, width(n) / 2)
    s["name"] = f"{scene}_{n}"
    return s


def files():
    """{path: text} of every scale experiment."""
    out = {}
    for scene, make in (("forest", forest), ("street", street)):
        experiment = yaml.safe_load((ROOT / "experiments" / f"{scene}.yaml").read_text())
        base = yaml.safe_load((ROOT / "scenes" / f"{scene}.yaml").read_text())
        for n in SIZES:
            e = dict(experiment)
            e["scene"] = scaled(scene, base, n, make)
            e["parallel_episodes"] = max(1, min(8, 40 // n))
            if scene == "forest" and n > 5:
                e["expert"] = dict(e.get("expert", {}), **FOREST_TEACHER)
            header = (f"# Scale study, {n} drones ({scene}): written by experiments/studies/make_scale.py "
                      f"from experiments/{scene}.yaml and scenes/{scene}.yaml; do not edit by hand.\n")
            out[HERE / "scale" / f"{scene}_{n}.yaml"] = header + yaml.safe_dump(
                e, sort_keys=False, default_flow_style=None, width=120)
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--check", action="store_true", help="compare with the files instead of writing them")
    args = parser.parse_args()
    stale = []
    for path, text in files().items():
        if not args.check:
            path.write_text(text)
        elif not path.exists() or path.read_text() != text:
            stale.append(path.relative_to(ROOT))
    if stale:
        sys.exit("make_scale.py --check: out of date (rerun experiments/studies/make_scale.py): "
                 + ", ".join(map(str, stale)))


if __name__ == "__main__":
    main()
