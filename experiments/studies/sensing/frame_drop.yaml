# Sensing study (issue 29): success and d_min_uav against faults.frame_drop, frame drops (probability per agent and tick).
# The students (panorama forest and street, forward-camera street) at each level; the expert plans
# from ground truth and never reads a frame, so it is not in this sweep.
#   swarmsim sweep experiments/studies/sensing/frame_drop.yaml --out runs/sensing/frame_drop --reuse runs/sensing
#   /usr/bin/python3 experiments/plot.py runs/sensing/frame_drop --against faults.frame_drop
name: sensing_frame_drop
set:
  seed: 0
  episodes: 20
zip:
  - base: [../../forest.yaml, ../../street.yaml, ../../street_forward.yaml]
    policy: ["student:policies/models/forest.weights", "student:policies/models/street.weights",
             "student:policies/models/street_forward.weights"]
  - faults.frame_drop: [0, 0.1, 0.2, 0.4, 0.6]
