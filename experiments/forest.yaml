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
# Rewards for learners (Python VecEnv, policies/rl/; nothing else reads them;
# experiments/results/rl_baselines.md has the probes and runs behind each value). Every per-tick
# term is negative: the crash must cost more than flying on does, or crashing early pays. At 500 a
# forest PPO critic valued the ticks before a crash below the crash itself, and its drones flew
# into the ground; at 2000 they did not. Separation (quartic in distance) at the engine's 0.02 outweighs
# migration once drones spread out; 0.005 does not. The clearance terms (eqs. 8-9 as penalties
# inside d_agent, d_obstacle) are 5 here, as in the forest runs since session 31.
reward:
  w_sep: 0.005
  w_u: 0.1
  w_agent: 5
  w_obstacle: 5
  crash_penalty: 2000
  waypoint_bonus: 10
