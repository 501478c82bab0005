# DAgger for the random-street student (issue 28): dagger_street.yaml's recipe over street
# layouts drawn per episode (scenes/street_random.yaml, every collection episode its own layout).
#   swarmsim train experiments/dagger_street_random.yaml --out runs/street15                # 45 min on 2 cores
#   swarmsim train experiments/dagger_street_random.yaml --refit runs/street15 --out runs/street15_refit \
#       --param takeover_weight=10 --param epochs=30                                     # 28 min
# policies/models/street_random.weights is the refit's student.weights (as street.weights is a refit
# of its run), chosen over rounds 5-7 of the run on validation layouts (family 3, seeds 500-519).
# Its teacher keeps 0.1 m more from the drones than the Table 1 expert: taught by that expert itself,
# the student came 9.6 % closer to its neighbours on validation, and by one with 0.2 m more, 7.3 %
# farther (experiments/results/generalisation.md, sessions 28, 29 and 38).
# then: swarmsim sweep experiments/studies/generalisation_street.yaml --out runs/generalisation_street
#       (and generalisation_swarm.yaml)
# The training distribution, stated in scenes/street_random.yaml: right and left turns, main street
# 14-20 m wide (the paper's 16 m inside), cross street 14-18 m wide meeting it at y = 38-50 m,
# blocks 12-26 m high, layout family random_street.seed 1. The generalisation table evaluates
# family 2 and 11 m / 26 m streets on seeds 20-39 (collection seeds are 1000+).
# Twice the street student's rounds: each episode is one layout.
experiment: street.yaml
# Frames as in the experiment (gray 720x360 panorama; depth 224x224, pooled to 32x32).
set:
  - scene=../scenes/street_random.yaml
  - sim.t_max=60       # s, collection episodes end at success or here
  - expert.d_agent_safety=1.5   # m, the Table 1 expert keeps 1.4
seed: 1000              # collection episodes use seeds 1000+, layout family 1
iterations: 6           # DAgger collection rounds with the student after the expert rollouts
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
