# DAgger for a street student on the paper's forward cameras (issue 24; experiments/street_forward.yaml).
#   swarmsim train experiments/dagger_street_forward.yaml --out runs/dagger_street_forward   # ~35 min on 2 busy cores
# then: swarmsim eval experiments/street_forward.yaml --policy student:runs/dagger_street_forward/student.weights
# policies/models/street_forward.weights is this file's run (experiments/results/forward_cameras.md).
experiment: street_forward.yaml
set:
  - sim.t_max=60       # s, collection episodes end at success or here
  - student.train.loss=l2
  - student.tcn_dilations=[1,2,4,8,4]  # receptive field 20 ticks = 2 s, the teacher's fov.memory
  - expert.d_agent_safety=1.6   # m, 0.2 m more than the eval's expert: students keep less than their teacher
  - expert.vz_max=0.3           # m/s, a nearly level teacher: drones stacked vertically are out of both cameras
seed: 1000              # collection episodes use seeds 1000+ (the eval uses 0..19, fresh seeds 20..39)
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
