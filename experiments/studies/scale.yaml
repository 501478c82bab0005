# Scale study (issue 29): 5, 10, 20, 50 and 100 drones in a forest and a street widened for the
# formation (experiments/studies/make_scale.py writes scale/*.yaml and says how; five drones fly
# the paper's scenes). Students trained on five. scale_table.py gives success, the Table 1 means,
# collisions per drone-minute and the figure; per-stage wall time per agent-step is `swarmsim bench`.
#   /usr/bin/python3 experiments/studies/make_scale.py
#   swarmsim sweep experiments/studies/scale.yaml --out runs/scale
#   /usr/bin/python3 experiments/studies/scale_table.py runs/scale --out experiments/results
#   for n in 5 10 20 50 100; do swarmsim bench experiments/studies/scale/forest_$n.yaml --episodes 2 --steps 50 \
#     --policy student:policies/models/forest.weights; done
name: scale
set:
  seed: 0
  episodes: 20
zip:
  base: [scale/forest_5.yaml, scale/forest_5.yaml, scale/forest_10.yaml, scale/forest_10.yaml,
         scale/forest_20.yaml, scale/forest_20.yaml, scale/forest_50.yaml, scale/forest_50.yaml,
         scale/forest_100.yaml, scale/forest_100.yaml, scale/street_5.yaml, scale/street_5.yaml,
         scale/street_10.yaml, scale/street_10.yaml, scale/street_20.yaml, scale/street_20.yaml,
         scale/street_50.yaml, scale/street_50.yaml, scale/street_100.yaml, scale/street_100.yaml]
  policy: [expert, "student:policies/models/forest.weights", expert, "student:policies/models/forest.weights",
           expert, "student:policies/models/forest.weights", expert, "student:policies/models/forest.weights",
           expert, "student:policies/models/forest.weights", expert, "student:policies/models/street.weights",
           expert, "student:policies/models/street.weights", expert, "student:policies/models/street.weights",
           expert, "student:policies/models/street.weights", expert, "student:policies/models/street.weights"]
