# Scale study, 10 drones (street): written by experiments/studies/make_scale.py from experiments/street.yaml and scenes/street.yaml; do not edit by hand.
scene:
  name: street_10
  ground: true
  obstacle_metric: false
  acceptance_radius: 11.25
  boxes:
  - min: [-38.75, -20.0, 0.0]
    max: [-16.75, 44.0, 18.0]
    material: 2
  - min: [-38.75, 60.0, 0.0]
    max: [-16.75, 110.0, 24.0]
    material: 2
  - min: [16.75, -20.0, 0.0]
    max: [44.75, 44.0, 15.0]
    material: 2
  - min: [50.75, -20.0, 0.0]
    max: [88.75, 44.0, 20.0]
    material: 2
  - min: [16.75, 60.0, 0.0]
    max: [44.75, 110.0, 21.0]
    material: 2
  - min: [50.75, 60.0, 0.0]
    max: [88.75, 110.0, 16.0]
    material: 2
  random_starts:
    enabled: false
    count: 5
    region_min: [-5.5, -10.0, 5.0]
    region_max: [5.5, 1.0, 5.0]
    min_separation: 2.5
  starts:
  - [-11.25, 0.0, 5.0]
  - [-8.75, 1.0, 5.0]
  - [-6.25, 0.0, 5.0]
  - [-3.75, 1.0, 5.0]
  - [-1.25, 0.0, 5.0]
  - [1.25, 1.0, 5.0]
  - [3.75, 0.0, 5.0]
  - [6.25, 1.0, 5.0]
  - [8.75, 0.0, 5.0]
  - [11.25, 1.0, 5.0]
  waypoints:
  - [0.0, 30.0, 5.0]
  - [4.0, 52.0, 5.0]
  - [48.75, 52.0, 5.0]
seed: 0
episodes: 1
policy: flocking
sim: {t_max: 100.0}
sensors:
  gray: {projection: equirectangular, hfov_deg: 360, width: 720, height: 360}
reward: {w_sep: 0.005, w_u: 0.1, w_agent: 50, w_obstacle: 50, crash_penalty: 2000, waypoint_bonus: 10}
parallel_episodes: 4
