#!/bin/bash
# plot.py draws every figure from a tiny sweep's outputs as non-empty PNGs, and prints the tails
# table and the metrics against a sweep axis.
# usage: plot_test.sh SWARMSIM SOURCE_DIR WORK_DIR PYTHON
set -euo pipefail
swarmsim=$1 src=$2 work=$3 python=$4
rm -rf "$work" && mkdir -p "$work"
"$swarmsim" sweep "$src/tests/experiments/tiny_sweep.yaml" --out "$work/sweep" --cells 'seed-(0|3)' >"$work/sweep.log" 2>&1
"$swarmsim" collect "$work/sweep" >/dev/null
"$python" "$src/experiments/plot.py" "$work/sweep" --out "$work/figures" --tails >"$work/plot.log"
grep -q '| policy-flocking__seed-0__episodes-1 | drone |' "$work/plot.log" ||
  { echo "FAIL: no distance quantiles for the flocking cell"; cat "$work/plot.log"; exit 1; }
# Against the seed axis: one row per (policy, seed), the seed-3 cell's two episodes pooled.
"$python" "$src/experiments/plot.py" "$work/sweep" --out "$work/figures" --against seed >"$work/against.log"
for row in '| forest | goal | 0 |' '| forest | goal | 3 |' '| forest | flocking | 0 |' '| forest | flocking | 3 |'; do
  grep -F "$row" "$work/against.log" | grep -q '| 1 |$\|| 2 |$' ||
    { echo "FAIL: no row '$row' in the --against table"; cat "$work/against.log"; exit 1; }
done
grep -F '| forest | goal | 3 |' "$work/against.log" | grep -q '| 2 |$' ||
  { echo "FAIL: the seed-3 cell's two episodes are not pooled"; cat "$work/against.log"; exit 1; }
# Split by a second axis (zipped with the seed here): one line per episode count, named by the cell.
"$python" "$src/experiments/plot.py" "$work/sweep" --out "$work/figures_by" --against seed --by episodes >"$work/by.log"
for row in '| forest | goal | 1 | 0 |' '| forest | goal | 2 | 3 |' '| forest | flocking | 2 | 3 |'; do
  grep -qF "$row" "$work/by.log" || { echo "FAIL: no row '$row' in the --by table"; cat "$work/by.log"; exit 1; }
done
[ "$(grep -c '^| forest |' "$work/by.log")" = 4 ] || { echo "FAIL: --by episodes should give 4 rows"; cat "$work/by.log"; exit 1; }
if "$python" "$src/experiments/plot.py" "$work/sweep" --out "$work/figures_by" --against seed --by no.such_key 2>"$work/by_bad.log"; then
  echo "FAIL: --by an unknown key was accepted"; exit 1
fi
grep -q "no key 'no.such_key'" "$work/by_bad.log" || { echo "FAIL: unclear --by error"; cat "$work/by_bad.log"; exit 1; }
expected="table1.png distance_tails.png seed_study.png"
for cell in policy-goal__seed-0__episodes-1 policy-flocking__seed-0__episodes-1; do
  expected+=" ${cell}_trajectories.png ${cell}_distances.png ${cell}_obstacles_speed.png"
done
for f in $expected; do
  png=$work/figures/$f
  [ -s "$png" ] || { echo "FAIL: $png missing or empty"; exit 1; }
  [ "$(head -c 8 "$png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || { echo "FAIL: $png is not a PNG"; exit 1; }
  [ "$(stat -c %s "$png")" -gt 10000 ] || { echo "FAIL: $png is suspiciously small"; exit 1; }
done
# A forest drawn per episode: the top view is the episode's own (scene_<seed>.yaml), not the
# distribution config.yaml holds.
"$swarmsim" run "$src/experiments/forest.yaml" --set scene=../scenes/forest_random.yaml --set sim.t_max=1 \
  --policy goal --episodes 2 --seed 5 --out "$work/drawn" >"$work/drawn.log" 2>&1
"$python" - "$src/experiments" "$work/drawn" <<'PY' || { echo "FAIL: plot.py does not draw the episode's own scene"; exit 1; }
import sys
from pathlib import Path
import yaml
sys.path.insert(0, sys.argv[1])
import plot
folder = Path(sys.argv[2])
own = yaml.safe_load((folder / "scene_6.yaml").read_text())["cylinders"]
assert own and plot.load_run(folder, 6)[0]["scene"]["cylinders"] == own
assert plot.load_run(folder, 5)[0]["scene"]["cylinders"] != own
PY
"$python" "$src/experiments/plot.py" "$work/drawn" --out "$work/figures_drawn" >/dev/null
[ -s "$work/figures_drawn/drawn_trajectories.png" ] || { echo "FAIL: no top view of the drawn forest"; exit 1; }
echo "OK: $(echo $expected | wc -w) PNGs in $work/figures"
