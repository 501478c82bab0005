# Collective navigation in a street (paper section 3.1), 5 drones.
scene: ../scenes/street.yaml
seed: 0
episodes: 1
policy: flocking
sim:
  t_max: 100.0
