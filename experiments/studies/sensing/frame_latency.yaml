# Sensing study (issue 29): success and d_min_uav against faults.frame_latency, frame latency (ticks of 0.1 s).
# The students (panorama forest and street, forward-camera street) at each level; the expert plans
# from ground truth and never reads a frame, so it is not in this sweep.
#   swarmsim sweep experiments/studies/sensing/frame_latency.yaml --out runs/sensing/frame_latency --reuse runs/sensing
#   /usr/bin/python3 experiments/plot.py runs/sensing/frame_latency --against faults.frame_latency
name: sensing_frame_latency
set:
  seed: 0
  episodes: 20
zip:
  - base: [../../forest.yaml, ../../street.yaml, ../../street_forward.yaml]
    policy: ["student:policies/models/forest.weights", "student:policies/models/street.weights",
             "student:policies/models/street_forward.weights"]
  - faults.frame_latency: [0, 1, 2, 3, 5]
