# Generalisation table, held-out forests (issue 28): the expert, the grid student (forest.weights)
# and the random-forest student (forest_random.weights, experiments/dagger_forest_random.yaml) on
# Poisson forests neither student trained on, 20 episodes a cell on seeds 20-39.
#   swarmsim sweep experiments/studies/generalisation_forest.yaml --out runs/generalisation_forest
#   swarmsim collect runs/generalisation_forest
#   /usr/bin/python3 experiments/plot.py runs/generalisation_forest --against scene.random_forest.density
# Split: the students were trained on seeds 1000+ (forest.weights on the paper's grid;
# forest_random.weights over forest family random_forest.seed 1, scenes/forest_random.yaml);
# these cells fly seeds 20-39 in forest family 2. Nothing here was used to choose anything.
# Cells (one zip, crossed with the three policies):
# - density 0.005 trees per m^2 (below the training range 0.008-0.016), 0.010 and 0.014 (inside),
#   0.020 and 0.024 (above), trunks 0.5-1.0 m as trained;
# - 0.010 with trunks 1.0-1.5 m (thicker than any trained on);
# - the gap between trunks 3.6-5 m as trained, but 3.6 m (its low end) above the range: with gaps
#   up to 5 m the dart throwing stops short of 0.024 (68-88 trees where 88 were asked for on seeds
#   20-39); at 3.6 m every forest has its 74 or 88 trees.
# The paper's grid on fresh seeds and other swarm sizes: generalisation_swarm.yaml.
name: generalisation_forest
base: ../forest.yaml
set:
  scene: ../../scenes/forest_random.yaml
  seed: 20
  episodes: 20
  trajectories: true
  scene.random_forest.seed: 2
grid:
  policy: [expert, "student:policies/models/forest.weights", "student:policies/models/forest_random.weights"]
zip:
  - scene.random_forest.density: [0.005, 0.010, 0.014, 0.020, 0.024, 0.010]
    scene.random_forest.min_gap: [[3.6, 5], [3.6, 5], [3.6, 5], 3.6, 3.6, [3.6, 5]]
    scene.random_forest.radius_min: [0.5, 0.5, 0.5, 0.5, 0.5, 1.0]
    scene.random_forest.radius_max: [1.0, 1.0, 1.0, 1.0, 1.0, 1.5]
