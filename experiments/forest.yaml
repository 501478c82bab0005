# Formation navigation through the forest (paper section 3.2), 5 drones.
scene: ../scenes/forest.yaml
seed: 0
episodes: 1
policy: flocking
sim:
  t_max: 150.0
# The expert's neighbour set N_i(t) (eq. 1) is omnidirectional within R: with a 120 deg sector,
# drones flying side by side never see each other and the NMPC steers them into one another.
# The student still sees only its forward camera frames.
fov:
  omega_deg: 360
