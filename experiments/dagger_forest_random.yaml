# DAgger for the random-forest student (issue 28): dagger_forest.yaml's recipe over forests drawn
# per episode (scenes/forest_random.yaml, every collection episode its own forest).
#   swarmsim train experiments/dagger_forest_random.yaml --out runs/forest_random
# then: swarmsim sweep experiments/studies/generalisation_forest.yaml --out runs/generalisation_forest
#       (and generalisation_swarm.yaml)
# policies/models/forest_random.weights is to be a checkpoint of this run chosen on validation forests
# (family 3, seeds 500-519; results/generalisation.md has the command).
# The training distribution, stated in scenes/forest_random.yaml: density 0.008-0.016 trees per
# m^2 (the paper's grid, 0.0133, inside), trunk radius 0.5-1.0 m, 3.6-5 m between trunks, forest
# family random_forest.seed 1. The generalisation table evaluates family 2 on seeds 20-39, so no
# forest and no episode seed it reports was trained on (collection seeds are 1000+).
# What each setting below took (results/generalisation.md, sessions 28-44, each chosen on the
# validation forests):
# - the student reads its altitude: the teacher stacks drones in its column;
# - the teacher keeps more margin than Table 1's (1.6 m from drones, 2.0 m from trunks) and flies
#   at 1.5 m/s (v_max 1.8) instead of 2.05, a random-forest row with its speed stated; its episodes
#   take 109-135 s of the experiment's 150;
# - 16 forests a round, as many as round 0's expert rollouts: the student learns forests, not one;
# - mix.xi 100: the student flies its own mistakes, and the expert takes over only where it
#   predicts a collision. Algorithm 1's 0.5 m/s switch keeps collection on the expert's states, and
#   its students plateaued at 0-2 of 20 validation forests, losing most to drones meeting; without
#   it rounds 3 and 4 flew 8 and 15 of 20.
# Rounds 2-4 cost 28-31 min each on 2 cores, growing with the aggregate (training); collection of
# the student's own flights runs to the 150 s time limit more often than the expert's.
experiment: forest.yaml
# Frames as in the experiment (gray 720x360 panorama; depth 224x224, pooled to 32x32).
set:
  - scene=../scenes/forest_random.yaml
  - student.train.loss=l2
  - student.altitude_input=true
  - expert.d_agent_safety=1.6   # m, the Table 1 expert keeps 1.4 (as dagger_forest.yaml)
  - expert.d_obs_safety=2.0     # m, the Table 1 expert keeps 1.8
  - expert.v_ref=1.5            # m/s, the Table 1 expert flies 2.05
  - expert.v_max=1.8            # m/s
seed: 1000              # collection episodes use seeds 1000+, forest family 1
iterations: 10          # DAgger collection rounds with the student after the expert rollouts
initial_episodes: 16    # iteration 0: expert rollouts (whole episodes, up to sim.t_max)
episodes: 16            # episodes per DAgger iteration
parallel_episodes: 8
epochs: 10              # training epochs per round (each round continues from the last weights)
warm_start: true
mix:
  rule: switch          # the student acts unless the expert predicts a collision
  xi: 100               # m/s: no action gap hands a drone back to the expert
  horizon: 1.5          # s
  margin: 0.3           # m
