# DAgger for the street student (issue 6, paper section 2.3 and Algorithm 1).
#   swarmsim train experiments/dagger_street.yaml --out runs/dagger_street
# then: swarmsim eval experiments/street.yaml --policy student:runs/dagger_street/student.weights
# policies/models/street.weights is a refit of this run's data with the takeovers weighted:
#   swarmsim train experiments/dagger_street.yaml --refit runs/dagger_street --out runs/street_refit \
#       --param takeover_weight=10 --param epochs=30
experiment: street.yaml
# Frames as in the experiment (gray 720x360 panorama; depth 224x224, pooled to 32x32).
set:
  - sim.t_max=60       # s, collection episodes end at success or here
seed: 1000              # collection episodes use seeds 1000+ (the eval uses 0..19)
iterations: 3           # DAgger collection rounds with the student after the expert rollouts
initial_episodes: 10    # iteration 0: expert rollouts (whole episodes, up to sim.t_max)
episodes: 10            # episodes per DAgger iteration
parallel_episodes: 10
epochs: 10              # training epochs per round (each round continues from the last weights)
warm_start: true
mix:
  rule: switch          # Algorithm 1: student when |a_std - a_exp| < xi and no predicted collision
  xi: 0.5               # m/s
  horizon: 1.5          # s
  margin: 0.3           # m
