# Scale study, 20 drones (forest): written by experiments/studies/make_scale.py from experiments/forest.yaml and scenes/forest.yaml; do not edit by hand.
scene:
  name: forest_20
  ground: true
  obstacle_metric: true
  acceptance_radius: 11.25
  cylinders:
  - {x: -10.5, y: 7.5, radius: 1.0, height: 12.0}
  - {x: -3.5, y: 7.5, radius: 1.0, height: 12.0}
  - {x: 3.5, y: 7.5, radius: 1.0, height: 12.0}
  - {x: 10.5, y: 7.5, radius: 1.0, height: 12.0}
  - {x: 17.5, y: 7.5, radius: 1.0, height: 12.0}
  - {x: 24.5, y: 7.5, radius: 1.0, height: 12.0}
  - {x: 31.5, y: 7.5, radius: 1.0, height: 12.0}
  - {x: 38.5, y: 7.5, radius: 1.0, height: 12.0}
  - {x: 45.5, y: 7.5, radius: 1.0, height: 12.0}
  - {x: 52.5, y: 7.5, radius: 1.0, height: 12.0}
  - {x: -10.5, y: 17.5, radius: 1.0, height: 12.0}
  - {x: -3.5, y: 17.5, radius: 1.0, height: 12.0}
  - {x: 3.5, y: 17.5, radius: 1.0, height: 12.0}
  - {x: 10.5, y: 17.5, radius: 1.0, height: 12.0}
  - {x: 17.5, y: 17.5, radius: 1.0, height: 12.0}
  - {x: 24.5, y: 17.5, radius: 1.0, height: 12.0}
  - {x: 31.5, y: 17.5, radius: 1.0, height: 12.0}
  - {x: 38.5, y: 17.5, radius: 1.0, height: 12.0}
  - {x: 45.5, y: 17.5, radius: 1.0, height: 12.0}
  - {x: 52.5, y: 17.5, radius: 1.0, height: 12.0}
  - {x: -10.5, y: 27.5, radius: 1.0, height: 12.0}
  - {x: -3.5, y: 27.5, radius: 1.0, height: 12.0}
  - {x: 3.5, y: 27.5, radius: 1.0, height: 12.0}
  - {x: 10.5, y: 27.5, radius: 1.0, height: 12.0}
  - {x: 17.5, y: 27.5, radius: 1.0, height: 12.0}
  - {x: 24.5, y: 27.5, radius: 1.0, height: 12.0}
  - {x: 31.5, y: 27.5, radius: 1.0, height: 12.0}
  - {x: 38.5, y: 27.5, radius: 1.0, height: 12.0}
  - {x: 45.5, y: 27.5, radius: 1.0, height: 12.0}
  - {x: 52.5, y: 27.5, radius: 1.0, height: 12.0}
  - {x: -10.5, y: 37.5, radius: 1.0, height: 12.0}
  - {x: -3.5, y: 37.5, radius: 1.0, height: 12.0}
  - {x: 3.5, y: 37.5, radius: 1.0, height: 12.0}
  - {x: 10.5, y: 37.5, radius: 1.0, height: 12.0}
  - {x: 17.5, y: 37.5, radius: 1.0, height: 12.0}
  - {x: 24.5, y: 37.5, radius: 1.0, height: 12.0}
  - {x: 31.5, y: 37.5, radius: 1.0, height: 12.0}
  - {x: 38.5, y: 37.5, radius: 1.0, height: 12.0}
  - {x: 45.5, y: 37.5, radius: 1.0, height: 12.0}
  - {x: 52.5, y: 37.5, radius: 1.0, height: 12.0}
  - {x: -10.5, y: 47.5, radius: 1.0, height: 12.0}
  - {x: -3.5, y: 47.5, radius: 1.0, height: 12.0}
  - {x: 3.5, y: 47.5, radius: 1.0, height: 12.0}
  - {x: 10.5, y: 47.5, radius: 1.0, height: 12.0}
  - {x: 17.5, y: 47.5, radius: 1.0, height: 12.0}
  - {x: 24.5, y: 47.5, radius: 1.0, height: 12.0}
  - {x: 31.5, y: 47.5, radius: 1.0, height: 12.0}
  - {x: 38.5, y: 47.5, radius: 1.0, height: 12.0}
  - {x: 45.5, y: 47.5, radius: 1.0, height: 12.0}
  - {x: 52.5, y: 47.5, radius: 1.0, height: 12.0}
  - {x: -10.5, y: 57.5, radius: 1.0, height: 12.0}
  - {x: -3.5, y: 57.5, radius: 1.0, height: 12.0}
  - {x: 3.5, y: 57.5, radius: 1.0, height: 12.0}
  - {x: 10.5, y: 57.5, radius: 1.0, height: 12.0}
  - {x: 17.5, y: 57.5, radius: 1.0, height: 12.0}
  - {x: 24.5, y: 57.5, radius: 1.0, height: 12.0}
  - {x: 31.5, y: 57.5, radius: 1.0, height: 12.0}
  - {x: 38.5, y: 57.5, radius: 1.0, height: 12.0}
  - {x: 45.5, y: 57.5, radius: 1.0, height: 12.0}
  - {x: 52.5, y: 57.5, radius: 1.0, height: 12.0}
  - {x: -10.5, y: 67.5, radius: 1.0, height: 12.0}
  - {x: -3.5, y: 67.5, radius: 1.0, height: 12.0}
  - {x: 3.5, y: 67.5, radius: 1.0, height: 12.0}
  - {x: 10.5, y: 67.5, radius: 1.0, height: 12.0}
  - {x: 17.5, y: 67.5, radius: 1.0, height: 12.0}
  - {x: 24.5, y: 67.5, radius: 1.0, height: 12.0}
  - {x: 31.5, y: 67.5, radius: 1.0, height: 12.0}
  - {x: 38.5, y: 67.5, radius: 1.0, height: 12.0}
  - {x: 45.5, y: 67.5, radius: 1.0, height: 12.0}
  - {x: 52.5, y: 67.5, radius: 1.0, height: 12.0}
  random_starts:
    enabled: false
    count: 5
    region_min: [15.0, -8.0, 3.0]
    region_max: [27.0, -1.0, 3.0]
    min_separation: 2.0
  starts:
  - [9.75, -2.0, 3.0]
  - [12.25, -1.0, 3.0]
  - [14.75, -2.0, 3.0]
  - [17.25, -1.0, 3.0]
  - [19.75, -2.0, 3.0]
  - [22.25, -1.0, 3.0]
  - [24.75, -2.0, 3.0]
  - [27.25, -1.0, 3.0]
  - [29.75, -2.0, 3.0]
  - [32.25, -1.0, 3.0]
  - [9.75, -6.0, 3.0]
  - [12.25, -5.0, 3.0]
  - [14.75, -6.0, 3.0]
  - [17.25, -5.0, 3.0]
  - [19.75, -6.0, 3.0]
  - [22.25, -5.0, 3.0]
  - [24.75, -6.0, 3.0]
  - [27.25, -5.0, 3.0]
  - [29.75, -6.0, 3.0]
  - [32.25, -5.0, 3.0]
  waypoints:
  - [21.0, 30.0, 3.0]
  - [35.0, 52.0, 3.0]
  - [21.0, 72.0, 3.0]
  - [21.0, -3.0, 3.0]
seed: 0
episodes: 1
policy: flocking
sim: {t_max: 150.0}
sensors:
  gray: {projection: equirectangular, hfov_deg: 360, width: 720, height: 360}
reward: {w_sep: 0.005, w_u: 0.1, w_agent: 5, w_obstacle: 5, crash_penalty: 2000, waypoint_bonus: 10}
parallel_episodes: 2
expert: {separation_same_way: true, separation_away_speed: 0.5, v_ref: 1.5, v_max: 1.8}
