# Scale study, 5 drones (street): written by experiments/studies/make_scale.py from experiments/street.yaml and scenes/street.yaml; do not edit by hand.
scene:
  name: street_5
  ground: true
  obstacle_metric: false
  acceptance_radius: 5.0
  boxes:
  - min: [-32.5, -20.0, 0.0]
    max: [-10.5, 44.0, 18.0]
    material: 2
  - min: [-32.5, 60.0, 0.0]
    max: [-10.5, 110.0, 24.0]
    material: 2
  - min: [10.5, -20.0, 0.0]
    max: [38.5, 44.0, 15.0]
    material: 2
  - min: [44.5, -20.0, 0.0]
    max: [82.5, 44.0, 20.0]
    material: 2
  - min: [10.5, 60.0, 0.0]
    max: [38.5, 110.0, 21.0]
    material: 2
  - min: [44.5, 60.0, 0.0]
    max: [82.5, 110.0, 16.0]
    material: 2
  starts:
  - [-2.5, 0.0, 5.0]
  - [0.0, 0.0, 5.0]
  - [2.5, 0.0, 5.0]
  - [-1.25, -2.5, 5.0]
  - [1.25, -2.5, 5.0]
  waypoints:
  - [0.0, 30.0, 5.0]
  - [4.0, 52.0, 5.0]
  - [42.5, 52.0, 5.0]
seed: 0
episodes: 1
policy: flocking
sim: {t_max: 100.0}
sensors:
  gray: {projection: equirectangular, hfov_deg: 360, width: 720, height: 360}
reward: {w_sep: 0.005, w_u: 0.01, crash_penalty: 500, waypoint_bonus: 10}
parallel_episodes: 8
