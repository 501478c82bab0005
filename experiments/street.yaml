# Collective navigation in a street (paper section 3.1), 5 drones.
scene: ../scenes/street.yaml
seed: 0
episodes: 1
policy: flocking
sim:
  t_max: 100.0
# N_i(t) of eq. (1) is the 120 deg sector (fov.omega_deg) that the gray camera sees, so the
# expert's separation (eq. 4) reacts to the drones the student can detect; its safety rows
# (eq. 8) cover every drone within R (expert.safety_neighbours: range).
sensors:
  gray:
    hfov_deg: 120
