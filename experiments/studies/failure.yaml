# Failure study (issue 29): 1 and 2 drones of five fail at times drawn per episode in 10-40 s and
# fall, hover in place (an obstacle the survivors see and must avoid) or vanish. Success and the
# metrics are the survivors' (metrics.json lists failed_agents); the unperturbed cells are Table 1's.
#   swarmsim sweep experiments/studies/failure.yaml --out runs/failure
#   swarmsim collect runs/failure
#   /usr/bin/python3 experiments/plot.py runs/failure --against failure.count --by failure.mode --by base
#   /usr/bin/python3 experiments/studies/failure_table.py runs/failure   # crashes by what they hit; failed drones left behind
name: failure
set:
  seed: 0
  episodes: 20
  failure.t_min: 10
  failure.t_max: 40
zip:
  base: [../forest.yaml, ../forest.yaml, ../street.yaml, ../street.yaml, ../street_forward.yaml]
  policy: [expert, "student:policies/models/forest.weights", expert, "student:policies/models/street.weights",
           "student:policies/models/street_forward.weights"]
grid:
  failure.count: [1, 2]
  failure.mode: [fall, hover, vanish]
