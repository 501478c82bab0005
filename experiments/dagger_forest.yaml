# DAgger for the forest student (issue 6, paper section 2.3 and Algorithm 1).
#   swarmsim train experiments/dagger_forest.yaml --out runs/dagger_forest
# then: swarmsim eval experiments/forest.yaml --policy student:runs/dagger_forest/student.weights
experiment: forest.yaml
set: []
seed: 1000              # collection episodes use seeds 1000+ (the eval uses 0..19)
iterations: 2           # DAgger collection rounds with the student after the expert rollouts
initial_episodes: 6     # iteration 0: expert rollouts (whole episodes, up to sim.t_max)
episodes: 4             # episodes per DAgger iteration
parallel_episodes: 6
epochs: 12              # training epochs per round
warm_start: true
mix:
  rule: switch          # Algorithm 1: student when |a_std - a_exp| < xi and no predicted collision
  xi: 0.5               # m/s
  horizon: 1.5          # s
  margin: 0.3           # m
