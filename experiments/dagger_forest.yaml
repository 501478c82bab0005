# DAgger for the forest student (issue 6, paper section 2.3 and Algorithm 1).
#   swarmsim train experiments/dagger_forest.yaml --out runs/dagger_forest
# then: swarmsim eval experiments/forest.yaml --policy student:runs/dagger_forest/student.weights
# policies/models/forest.weights is this file's run, made with --param iterations=5 and then
# extended by `--resume` to 9 and to the 10 here (experiments/README.md, "DAgger students").
# The teacher is the expert with 0.2 m more clearance than the one Table 1 compares with: a
# student comes closer to trees and drones than its teacher in its closest moments, and with this
# margin those moments land on the Table 1 expert's (experiments/README.md, "A teacher with
# 0.2 m more margin"). The loss is L2: on the same data an L1 student did worse in the forest
# (1/20 against 7/20).
experiment: forest.yaml
# Frames as in the experiment (gray 720x360 panorama; depth 224x224, pooled to 32x32).
set:
  - sim.t_max=110       # s, collection episodes end at success or here
  - student.train.loss=l2
  - expert.d_agent_safety=1.6   # m, the Table 1 expert keeps 1.4
  - expert.d_obs_safety=2.0     # m, the Table 1 expert keeps 1.8
seed: 1000              # collection episodes use seeds 1000+ (the eval uses 0..19)
iterations: 10          # DAgger collection rounds with the student after the expert rollouts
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
