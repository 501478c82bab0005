# Sensing study (issue 29): success and d_min_uav against sensors.depth_noise, depth noise (sigma per metre of range).
# The students (panorama forest and street, forward-camera street) at each level; the expert plans
# from ground truth and never reads a frame, so it is not in this sweep.
#   swarmsim sweep experiments/studies/sensing/depth_noise.yaml --out runs/sensing/depth_noise --reuse runs/sensing
#   /usr/bin/python3 experiments/plot.py runs/sensing/depth_noise --against sensors.depth_noise
name: sensing_depth_noise
set:
  seed: 0
  episodes: 20
zip:
  - base: [../../forest.yaml, ../../street.yaml, ../../street_forward.yaml]
    policy: ["student:policies/models/forest.weights", "student:policies/models/street.weights",
             "student:policies/models/street_forward.weights"]
  - sensors.depth_noise: [0, 0.01, 0.02, 0.05, 0.1]
