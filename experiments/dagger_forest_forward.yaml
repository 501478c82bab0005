# DAgger for a forest student on the paper's forward cameras (issue 24; experiments/forest_forward.yaml).
#   swarmsim train experiments/dagger_forest_forward.yaml --out runs/dagger_forest_forward
# then: swarmsim eval experiments/forest_forward.yaml --policy student:runs/dagger_forest_forward/student.weights
experiment: forest_forward.yaml
set:
  - sim.t_max=110       # s, collection episodes end at success or here
  - student.train.loss=l2
  - student.tcn_dilations=[1,2,4,8,4]  # receptive field 20 ticks = 2 s, the teacher's fov.memory
seed: 1000              # collection episodes use seeds 1000+ (the eval uses 0..19, fresh seeds 20..39)
iterations: 10          # DAgger collection rounds with the student after the expert rollouts
initial_episodes: 8     # iteration 0: expert rollouts (whole episodes, up to sim.t_max)
episodes: 8             # episodes per DAgger iteration
parallel_episodes: 8
epochs: 10              # training epochs per round (each round continues from the last weights)
warm_start: true
mix:
  rule: switch          # Algorithm 1: student when |a_std - a_exp| < xi and no predicted collision
  xi: 0.5               # m/s
  horizon: 1.5          # s
  margin: 0.3           # m
