# Wind study (issue 29): success against the mean wind speed, a crosswind (+x, across the first
# leg of both routes) with Dryden gusts of 20 % of the mean per horizontal axis (10 % vertical),
# L = 30 m. The drag law (quad.drag 0.1 N s/m, kv 3 /s) lets a hovering drone drift at w / 30.
#   swarmsim sweep experiments/studies/wind.yaml --out runs/wind
#   /usr/bin/python3 experiments/plot.py runs/wind --against wind.mean
name: wind
set:
  seed: 0
  episodes: 20
zip:
  - base: [../forest.yaml, ../forest.yaml, ../street.yaml, ../street.yaml]
    policy: [expert, "student:policies/models/forest.weights", expert, "student:policies/models/street.weights"]
  - wind.mean: [[0, 0, 0], [2, 0, 0], [4, 0, 0], [6, 0, 0], [8, 0, 0]]
    wind.gust_sigma: [[0, 0, 0], [0.4, 0.4, 0.2], [0.8, 0.8, 0.4], [1.2, 1.2, 0.6], [1.6, 1.6, 0.8]]
