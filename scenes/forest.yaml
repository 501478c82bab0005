# Formation navigation through a forest (paper section 3.2, Figure 9).
# 49 cylinders of radius 1 m on a regular grid, 7 m apart in x and 10 m apart in y, filling
# a 49 m x 75 m region; five drones start in formation at the edge (2 m lateral and
# longitudinal separation), visit three targets in sequence, then return to the start.
name: forest
ground: true
obstacle_metric: true
acceptance_radius: 3.0
cylinders:
  - {x: 3.5, y: 7.5, radius: 1.0, height: 12.0}
  - {x: 10.5, y: 7.5, radius: 1.0, height: 12.0}
  - {x: 17.5, y: 7.5, radius: 1.0, height: 12.0}
  - {x: 24.5, y: 7.5, radius: 1.0, height: 12.0}
  - {x: 31.5, y: 7.5, radius: 1.0, height: 12.0}
  - {x: 38.5, y: 7.5, radius: 1.0, height: 12.0}
  - {x: 45.5, y: 7.5, radius: 1.0, height: 12.0}
  - {x: 3.5, y: 17.5, radius: 1.0, height: 12.0}
  - {x: 10.5, y: 17.5, radius: 1.0, height: 12.0}
  - {x: 17.5, y: 17.5, radius: 1.0, height: 12.0}
  - {x: 24.5, y: 17.5, radius: 1.0, height: 12.0}
  - {x: 31.5, y: 17.5, radius: 1.0, height: 12.0}
  - {x: 38.5, y: 17.5, radius: 1.0, height: 12.0}
  - {x: 45.5, y: 17.5, radius: 1.0, height: 12.0}
  - {x: 3.5, y: 27.5, radius: 1.0, height: 12.0}
  - {x: 10.5, y: 27.5, radius: 1.0, height: 12.0}
  - {x: 17.5, y: 27.5, radius: 1.0, height: 12.0}
  - {x: 24.5, y: 27.5, radius: 1.0, height: 12.0}
  - {x: 31.5, y: 27.5, radius: 1.0, height: 12.0}
  - {x: 38.5, y: 27.5, radius: 1.0, height: 12.0}
  - {x: 45.5, y: 27.5, radius: 1.0, height: 12.0}
  - {x: 3.5, y: 37.5, radius: 1.0, height: 12.0}
  - {x: 10.5, y: 37.5, radius: 1.0, height: 12.0}
  - {x: 17.5, y: 37.5, radius: 1.0, height: 12.0}
  - {x: 24.5, y: 37.5, radius: 1.0, height: 12.0}
  - {x: 31.5, y: 37.5, radius: 1.0, height: 12.0}
  - {x: 38.5, y: 37.5, radius: 1.0, height: 12.0}
  - {x: 45.5, y: 37.5, radius: 1.0, height: 12.0}
  - {x: 3.5, y: 47.5, radius: 1.0, height: 12.0}
  - {x: 10.5, y: 47.5, radius: 1.0, height: 12.0}
  - {x: 17.5, y: 47.5, radius: 1.0, height: 12.0}
  - {x: 24.5, y: 47.5, radius: 1.0, height: 12.0}
  - {x: 31.5, y: 47.5, radius: 1.0, height: 12.0}
  - {x: 38.5, y: 47.5, radius: 1.0, height: 12.0}
  - {x: 45.5, y: 47.5, radius: 1.0, height: 12.0}
  - {x: 3.5, y: 57.5, radius: 1.0, height: 12.0}
  - {x: 10.5, y: 57.5, radius: 1.0, height: 12.0}
  - {x: 17.5, y: 57.5, radius: 1.0, height: 12.0}
  - {x: 24.5, y: 57.5, radius: 1.0, height: 12.0}
  - {x: 31.5, y: 57.5, radius: 1.0, height: 12.0}
  - {x: 38.5, y: 57.5, radius: 1.0, height: 12.0}
  - {x: 45.5, y: 57.5, radius: 1.0, height: 12.0}
  - {x: 3.5, y: 67.5, radius: 1.0, height: 12.0}
  - {x: 10.5, y: 67.5, radius: 1.0, height: 12.0}
  - {x: 17.5, y: 67.5, radius: 1.0, height: 12.0}
  - {x: 24.5, y: 67.5, radius: 1.0, height: 12.0}
  - {x: 31.5, y: 67.5, radius: 1.0, height: 12.0}
  - {x: 38.5, y: 67.5, radius: 1.0, height: 12.0}
  - {x: 45.5, y: 67.5, radius: 1.0, height: 12.0}
# Other swarm sizes (random_starts.enabled, count): drones drawn in the start area (the five starts' box widened by 2 m, 2 m apart as they are).
random_starts: {enabled: false, count: 5, region_min: [15.0, -8.0, 3.0], region_max: [27.0, -1.0, 3.0], min_separation: 2.0}
starts:
  - [17.0, -4.0, 3.0]
  - [19.0, -2.0, 3.0]
  - [21.0, -4.0, 3.0]
  - [23.0, -2.0, 3.0]
  - [25.0, -4.0, 3.0]
waypoints:
  - [21.0, 30.0, 3.0]
  - [35.0, 52.0, 3.0]
  - [21.0, 72.0, 3.0]
  - [21.0, -3.0, 3.0]
