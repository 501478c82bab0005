# Sensing study (issue 29): success and d_min_uav against sensors.exposure, motion blur (exposure in s, 8 sub-frame instants).
# The students (panorama forest and street, forward-camera street) at each level; the expert plans
# from ground truth and never reads a frame, so it is not in this sweep.
#   swarmsim sweep experiments/studies/sensing/blur.yaml --out runs/sensing/blur --reuse runs/sensing
#   /usr/bin/python3 experiments/plot.py runs/sensing/blur --against sensors.exposure
name: sensing_blur
set:
  seed: 0
  episodes: 20
zip:
  - base: [../../forest.yaml, ../../street.yaml, ../../street_forward.yaml]
    policy: ["student:policies/models/forest.weights", "student:policies/models/street.weights",
             "student:policies/models/street_forward.weights"]
  - sensors.exposure: [0, 0.005, 0.01, 0.02, 0.04]
