# Sensing study (issue 29): success and d_min_uav against faults.false_positives, spurious boxes per frame (Poisson mean).
# The students (panorama forest and street, forward-camera street) at each level; the expert plans
# from ground truth and never reads a frame, so it is not in this sweep.
#   swarmsim sweep experiments/studies/sensing/false_positives.yaml --out runs/sensing/false_positives --reuse runs/sensing
#   /usr/bin/python3 experiments/plot.py runs/sensing/false_positives --against faults.false_positives
name: sensing_false_positives
set:
  seed: 0
  episodes: 20
zip:
  - base: [../../forest.yaml, ../../street.yaml, ../../street_forward.yaml]
    policy: ["student:policies/models/forest.weights", "student:policies/models/street.weights",
             "student:policies/models/street_forward.weights"]
  - faults.false_positives: [0, 0.25, 0.5, 1, 2]
