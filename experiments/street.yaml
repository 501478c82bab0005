# Collective navigation in a street (paper section 3.1), 5 drones.
scene: ../scenes/street.yaml
seed: 0
episodes: 1
policy: flocking
sim:
  t_max: 100.0
# N_i(t) of eq. (1) is the 120 deg sector ahead (fov.omega_deg; d_g and phi_order average over
# it). The expert's separation (eq. 4) and safety rows (eq. 8) cover every drone within R, beside
# and behind it too (expert.separation_neighbours and safety_neighbours: range), so the gray
# camera the student detects drones on is a 360 deg cylindrical panorama (0.5 deg per pixel,
# +-46 deg vertically). Students with a 120 deg camera flew into drones beside them, with 240 deg
# into drones cutting in from behind at the turns (experiments/README.md, "DAgger students").
sensors:
  gray:
    projection: cylindrical
    hfov_deg: 360
    width: 720
    height: 240
