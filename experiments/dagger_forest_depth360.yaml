# The forest DAgger run of dagger_forest.yaml with a depth panorama instead of the forward
# 224x224 depth camera (experiments/README.md, "A depth panorama"): 360 x 90 deg equirectangular,
# 512x128, min-pooled to 16x64 (the same 1,024 inputs as the 32x32 of the forward camera).
#   swarmsim train experiments/dagger_forest_depth360.yaml --out runs/forest_d360
# Its students only run on the frames they were trained on, so evaluate with the same cameras:
#   swarmsim eval experiments/forest.yaml --policy student:runs/forest_d360/student.weights \
#     --set sensors.depth.projection=equirectangular --set sensors.depth.hfov_deg=360 \
#     --set sensors.depth.width=512 --set sensors.depth.height=128
experiment: forest.yaml
set:
  - sim.t_max=110       # s, collection episodes end at success or here
  - student.train.loss=l2
  - sensors.depth.projection=equirectangular
  - sensors.depth.hfov_deg=360
  - sensors.depth.width=512
  - sensors.depth.height=128
  - student.depth_height=16
  - student.depth_width=64
seed: 1000              # collection episodes use seeds 1000+ (the eval uses 0..19)
iterations: 9           # DAgger collection rounds with the student after the expert rollouts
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
