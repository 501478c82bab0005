# DAgger for the random-forest student (issue 28): dagger_forest.yaml's recipe over forests drawn
# per episode (scenes/forest_random.yaml, every collection episode its own forest).
#   swarmsim train experiments/dagger_forest_random.yaml --out runs/forest_random
# then: swarmsim sweep experiments/studies/generalisation_forest.yaml --out runs/generalisation_forest
#       (and generalisation_swarm.yaml)
# policies/models/forest_random.weights is to be a checkpoint of this run chosen on validation forests
# (family 3, seeds 500-519). The student reads the altitude (student.altitude_input): without it
# rounds 1-8 flew at most 2 of the 20 validation forests, most losses drones that had been stacked
# 0.5-1.8 m apart meeting (results/generalisation.md, session 30).
# The training distribution, stated in scenes/forest_random.yaml: density 0.008-0.016 trees per
# m^2 (the paper's grid, 0.0133, inside), trunk radius 0.5-1.0 m, 3.6-5 m between trunks, forest
# family random_forest.seed 1. The generalisation table evaluates family 2 on seeds 20-39, so no
# forest and no episode seed it reports was trained on (collection seeds are 1000+).
# Each episode is one forest, and the student has to see many to learn forests rather than one
# grid (agile_autonomy's DAgger likewise collects over several tree spacings): twice the grid
# student's expert rollouts, then its 8 episodes per round, for 6 rounds as the street's random run
# (`--resume --param iterations=10` extends it to the grid student's 10). Training on the
# aggregate, 10 epochs each round, is most of the cost and grows with every round: 16 episodes a
# round for 10 rounds would take about 7 h on 2 cores (round 0: 708 s; 30 s per epoch on its 74k samples).
experiment: forest.yaml
# Frames as in the experiment (gray 720x360 panorama; depth 224x224, pooled to 32x32).
set:
  - scene=../scenes/forest_random.yaml
  - sim.t_max=110       # s, collection episodes end at success or here
  - student.train.loss=l2
  - student.altitude_input=true   # the teacher stacks drones in its column; the student must hold a height
  - expert.d_agent_safety=1.6   # m, the Table 1 expert keeps 1.4 (as dagger_forest.yaml)
  - expert.d_obs_safety=2.0     # m, the Table 1 expert keeps 1.8
seed: 1000              # collection episodes use seeds 1000+, forest family 1
iterations: 6           # DAgger collection rounds with the student after the expert rollouts
initial_episodes: 16    # iteration 0: expert rollouts (whole episodes, up to sim.t_max)
episodes: 8             # episodes per DAgger iteration
parallel_episodes: 8
epochs: 10              # training epochs per round (each round continues from the last weights)
warm_start: true
mix:
  rule: switch          # Algorithm 1: student when |a_std - a_exp| < xi and no predicted collision
  xi: 0.5               # m/s
  horizon: 1.5          # s
  margin: 0.3           # m
