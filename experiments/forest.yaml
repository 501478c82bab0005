# Formation navigation through the forest (paper section 3.2), 5 drones.
scene: ../scenes/forest.yaml
seed: 0
episodes: 1
policy: flocking
sim:
  t_max: 150.0
# N_i(t) of eq. (1) is the 120 deg sector ahead (fov.omega_deg): the expert's separation (eq. 4)
# reacts to those drones only. Its safety rows (eq. 8) cover every drone within R
# (expert.safety_neighbours: range), beside it too, so the student's gray camera, the one it
# detects drones on, is a 240 deg cylindrical view (0.5 deg per pixel, +-46 deg vertically): with
# a 120 deg camera the students flew into drones beside them that they could not see.
sensors:
  gray:
    projection: cylindrical
    hfov_deg: 240
    width: 480
    height: 240
