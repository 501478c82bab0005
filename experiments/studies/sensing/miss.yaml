# Sensing study (issue 29): success and d_min_uav against sensors.detection_dropout, the detector's miss rate (probability per box).
# The students (panorama forest and street, forward-camera street) at each level; the expert plans
# from ground truth and never reads a frame, so it is not in this sweep.
#   swarmsim sweep experiments/studies/sensing/miss.yaml --out runs/sensing/miss --reuse runs/sensing
#   /usr/bin/python3 experiments/plot.py runs/sensing/miss --against sensors.detection_dropout
name: sensing_miss
set:
  seed: 0
  episodes: 20
zip:
  - base: [../../forest.yaml, ../../street.yaml, ../../street_forward.yaml]
    policy: ["student:policies/models/forest.weights", "student:policies/models/street.weights",
             "student:policies/models/street_forward.weights"]
  - sensors.detection_dropout: [0, 0.1, 0.2, 0.4, 0.8]
