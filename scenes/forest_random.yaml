# Forests drawn per episode (issue 28): the paper's forest task (scenes/forest.yaml: the same
# 49 m x 75 m region, starts and targets) over Poisson-disc forests, a new one every episode,
# drawn from (random_forest.seed, episode seed) by the counter RNG. This is the training
# distribution of experiments/dagger_forest_random.yaml:
# - density 0.008-0.016 trees per m^2: the paper's grid (49 trees in 3675 m^2 = 0.0133) lies
#   inside, with room on both sides (about 29 to 59 trees);
# - trunk radius 0.5-1.0 m per tree: the grid's 1 m trunks are the thickest seen;
# - free space between trunks 3.6-5 m: 3.6 m is the narrowest gap the expert passes
#   (d_obs_safety 1.8 m from either trunk), 5 m is the grid's gap across x (7 m - 2 r);
# - the discs around the start area (random_starts' box included: trunks at least 3 m from it)
#   and every target are left free, so no target is inside a trunk.
# Held-out forests (experiments/studies/generalisation_forest.yaml) change the density, the radius
# range and random_forest.seed (the family): seed 1 trains, seed 2 evaluates.
name: forest_random
ground: true
obstacle_metric: true
acceptance_radius: 3.0
per_episode: true
random_forest:
  enabled: true
  region_min: [0.0, 0.0, 0.0]
  region_max: [49.0, 75.0, 0.0]
  density: [0.008, 0.016]
  radius_min: 0.5
  radius_max: 1.0
  min_gap: [3.6, 5.0]
  height: 12.0
  seed: 1
  keep_clear:
    - [21.0, -4.5, 8.5]
    - [21.0, 30.0, 3.0]
    - [35.0, 52.0, 3.0]
    - [21.0, 72.0, 3.0]
# Other swarm sizes (random_starts.enabled, count): drones drawn in the start area (as scenes/forest.yaml).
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
