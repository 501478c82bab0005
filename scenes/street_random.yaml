# Streets drawn per episode (issue 28): the paper's street task (scenes/street.yaml: the same
# starts, three migration points, a main street north and a cross street) over layouts drawn
# from (random_street.seed, episode seed) by the counter RNG, a new one every episode. This is
# the training distribution of experiments/dagger_street_random.yaml:
# - turn right or left, each with probability 1/2 (a student trained on right turns alone flew no
#   left turn: experiments/results/generalisation.md);
# - main street 14-20 m wide (the paper's 16 m inside; starts reach |x| = 2.5 m);
# - cross street 14-18 m wide, its near kerb at y = 38-50 m (the paper's 44 m inside);
# - block heights 12-26 m, each block its own (the paper's are 15-24 m).
# The migration points follow the layout: 14 m short of the junction, a quarter of the width
# into the turn at the cross street's centre line, then 32 m past the main street's far kerb.
# Held-out layouts (experiments/studies/generalisation_street.yaml): right and left turns of
# random_street.seed 2 (seed 1 trains, seed 3 validates), and streets 11 m and 26 m wide.
name: street_random
ground: true
obstacle_metric: false
acceptance_radius: 3.0
per_episode: true
random_street:
  enabled: true
  turn: either
  width: [14.0, 20.0]
  cross_width: [14.0, 18.0]
  cross_at: [38.0, 50.0]
  height: [12.0, 26.0]
  altitude: 5.0
  seed: 1
# Other swarm sizes (random_starts.enabled, count): drones drawn in the start area (as scenes/street.yaml).
random_starts: {enabled: false, count: 5, region_min: [-5.5, -10.0, 5.0], region_max: [5.5, 1.0, 5.0], min_separation: 2.5}
starts:
  - [-2.5, 0.0, 5.0]
  - [0.0, 0.0, 5.0]
  - [2.5, 0.0, 5.0]
  - [-1.25, -2.5, 5.0]
  - [1.25, -2.5, 5.0]
