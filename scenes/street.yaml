# Collective navigation in a street (paper section 3.1, Figure 6).
# A 16 m wide street runs north (+y) between building blocks and meets a cross street at
# y = 44..60 that runs east. Five drones start about 2.5 m apart at 5 m altitude and share one
# list of migration points (r_acc = 3 m). The buildings line the route but stand outside the
# drones' paths, so d_min_obs is not reported (as in the paper's Table 1).
name: street
ground: true
obstacle_metric: false
acceptance_radius: 3.0
boxes:
  # west side of the main street
  - {min: [-30.0, -20.0, 0.0], max: [-8.0, 44.0, 18.0], material: 2}
  - {min: [-30.0, 60.0, 0.0], max: [-8.0, 110.0, 24.0], material: 2}
  # east side of the main street, south of the cross street
  - {min: [8.0, -20.0, 0.0], max: [36.0, 44.0, 15.0], material: 2}
  - {min: [42.0, -20.0, 0.0], max: [80.0, 44.0, 20.0], material: 2}
  # north side of the cross street
  - {min: [8.0, 60.0, 0.0], max: [36.0, 110.0, 21.0], material: 2}
  - {min: [42.0, 60.0, 0.0], max: [80.0, 110.0, 16.0], material: 2}
# Other swarm sizes (random_starts.enabled, count): drones drawn in the start area (x within 5.5 m of the axis, 2.5 m apart as the five are).
random_starts: {enabled: false, count: 5, region_min: [-5.5, -10.0, 5.0], region_max: [5.5, 1.0, 5.0], min_separation: 2.5}
starts:
  - [-2.5, 0.0, 5.0]
  - [0.0, 0.0, 5.0]
  - [2.5, 0.0, 5.0]
  - [-1.25, -2.5, 5.0]
  - [1.25, -2.5, 5.0]
waypoints:
  - [0.0, 30.0, 5.0]
  - [4.0, 52.0, 5.0]
  - [40.0, 52.0, 5.0]
