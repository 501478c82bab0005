# The forest DAgger run of dagger_forest.yaml with the boxes read as bearings
# (student.det_features: bearing, experiments/README.md, "Boxes as bearings"): the unit direction
# of a box centre and its angular extent instead of [x, y, size_x, size_y], whose x jumps from 1
# to 0 when a drone right behind crosses the panorama's seam. 5 iterations; extend a finished run
# with `--resume --param iterations=9`.
#   swarmsim train experiments/dagger_forest_bearing.yaml --out runs/forest_bearing
#   swarmsim eval experiments/forest.yaml --policy student:runs/forest_bearing/student.weights
experiment: forest.yaml
set:
  - sim.t_max=110       # s, collection episodes end at success or here
  - student.train.loss=l2
  - student.det_features=bearing
seed: 1000              # collection episodes use seeds 1000+ (the eval uses 0..19)
iterations: 5           # DAgger collection rounds with the student after the expert rollouts
initial_episodes: 8    # iteration 0: expert rollouts (whole episodes, up to sim.t_max)
episodes: 8            # episodes per DAgger iteration
parallel_episodes: 8
epochs: 10              # training epochs per round (each round continues from the last weights)
warm_start: true
mix:
  rule: switch          # Algorithm 1: student when |a_std - a_exp| < xi and no predicted collision
  xi: 0.5               # m/s
  horizon: 1.5          # s
  margin: 0.3           # m
