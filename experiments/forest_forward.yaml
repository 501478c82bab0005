# Formation navigation through the forest (paper section 3.2) with the paper's sensors (section 3): every drone
# sees only through its forward-facing cameras, a 720x540 gray camera (drones are detected on it)
# and a 224x224 depth camera, both mounted along the body x axis; the drone yaws with its line of
# sight L_i(t) of eq. (2), so the cameras look along L_i, Gaussian swing epsilon included.
# The gray camera's horizontal FOV is 120 deg: the paper gives none, and 120 deg is its own
# visual sector omega of eq. (1), so a drone the camera sees is a neighbour of N_i(t) and back.
# The depth camera keeps 90 deg (224x224 square pixels: 90 x 90 deg).
# The teacher separates (eq. 4) from N_i(t) only, as in the paper; its safety rows (eq. 8) still
# cover every drone within R (privileged), which keeps it from the drones beside it.
# Yaw glances (60 deg, 2 s) sweep both cameras over the drones beside, and N_i(t)'s expert copy
# keeps a drone for 2 s after it was last in view (fov.memory), as in street_forward.yaml.
# With them the teacher keeps 0.2 m more margin (the panorama students' DAgger teacher), and it
# separates only from drones flying towards its own migration point: at the turn-around point
# the drones that reached it fly back through the same 1 m gap between trees, and eq. (4)'s
# pull took a drone still short of the point home with them (time-outs in 3 of 20 episodes).
# Chosen on seeds 1000-1019: 20/20 (results/forward_cameras.md).
scene: ../scenes/forest.yaml
seed: 0
episodes: 1
policy: flocking
sim:
  t_max: 150.0
fov:
  memory: 2.0
los:
  glance_deg: 60
  glance_period: 2.0
sensors:
  gray:
    projection: pinhole
    hfov_deg: 120
    width: 720
    height: 540
  depth:
    projection: pinhole
    hfov_deg: 90
    width: 224
    height: 224
expert:
  separation_neighbours: fov
  d_agent_safety: 1.6   # m, eq. (8)
  d_obs_safety: 2.0     # m, eq. (9)
  separation_same_way: true
