# Sensing study (issue 29): success and d_min_uav against faults.depth_dropout, depth dropout (probability a pixel reads 0).
# The students (panorama forest and street, forward-camera street) at each level; the expert plans
# from ground truth and never reads a frame, so it is not in this sweep.
#   swarmsim sweep experiments/studies/sensing/depth_dropout.yaml --out runs/sensing/depth_dropout --reuse runs/sensing
#   /usr/bin/python3 experiments/plot.py runs/sensing/depth_dropout --against faults.depth_dropout
name: sensing_depth_dropout
set:
  seed: 0
  episodes: 20
zip:
  - base: [../../forest.yaml, ../../street.yaml, ../../street_forward.yaml]
    policy: ["student:policies/models/forest.weights", "student:policies/models/street.weights",
             "student:policies/models/street_forward.weights"]
  - faults.depth_dropout: [0, 0.001, 0.01, 0.05, 0.1]
