# Sensing study (issue 29): success and d_min_uav against faults.command_latency, command latency (ticks of 0.1 s).
# The students (panorama forest and street, forward-camera street) at each level, and the
# expert, which this one reaches too.
#   swarmsim sweep experiments/studies/sensing/command_latency.yaml --out runs/sensing/command_latency --reuse runs/sensing
#   /usr/bin/python3 experiments/plot.py runs/sensing/command_latency --against faults.command_latency
name: sensing_command_latency
set:
  seed: 0
  episodes: 20
zip:
  - base: [../../forest.yaml, ../../forest.yaml, ../../street.yaml, ../../street.yaml, ../../street_forward.yaml]
    policy: [expert, "student:policies/models/forest.weights", expert, "student:policies/models/street.weights",
             "student:policies/models/street_forward.weights"]
  - faults.command_latency: [0, 1, 2, 3, 5]
