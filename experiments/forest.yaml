# Formation navigation through the forest (paper section 3.2), 5 drones.
scene: ../scenes/forest.yaml
seed: 0
episodes: 1
policy: flocking
sim:
  t_max: 150.0
# N_i(t) of eq. (1) is the 120 deg sector ahead (fov.omega_deg; d_g and phi_order average over
# it). The expert's separation (eq. 4) and safety rows (eq. 8) cover every drone within R, beside,
# behind, above and below it too (expert.separation_neighbours and safety_neighbours:
# range), so the gray camera the student detects drones on is the full sphere, an
# equirectangular 360 x 180 deg panorama at 0.5 deg per pixel. Students with a 120 deg camera
# flew into drones beside them, with 240 deg into drones cutting in from behind at the turns, with
# a 360 x 92 deg cylindrical panorama into drones right below or above them
# (experiments/README.md, "DAgger students").
sensors:
  gray:
    projection: equirectangular
    hfov_deg: 360
    width: 720
    height: 360
# Rewards for learners (Python VecEnv, policies/rl/; nothing else reads them). The expert's cost
# weights make every per-tick reward negative, so with a crash penalty of 10 an early crash
# scores better than hovering or flying slowly; separation (quartic in distance) and control
# outweigh migration once drones spread out or brake hard.
# Here a crash (500) costs more than hovering's discounted migration cost (~4.2 / (1 - 0.99)),
# and flying the route well (about -110 per drone with flocking) beats both.
reward:
  w_sep: 0.005
  w_u: 0.01
  crash_penalty: 500
  waypoint_bonus: 10
