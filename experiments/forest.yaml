# Formation navigation through the forest (paper section 3.2), 5 drones.
scene: ../scenes/forest.yaml
seed: 0
episodes: 1
policy: flocking
sim:
  t_max: 150.0
