# Generalisation table, held-out street layouts (issue 28): the expert, the paper-street student
# (street.weights) and the random-street student (street_random.weights,
# experiments/dagger_street_random.yaml) on layouts neither trained on, 20 episodes a cell on
# seeds 20-39.
#   swarmsim sweep experiments/studies/generalisation_street.yaml --out runs/generalisation_street
#   swarmsim collect runs/generalisation_street
# Split: the students were trained on seeds 1000+ (street.weights on the paper's street;
# street_random.weights over right and left turns 14-20 m wide in layout family random_street.seed 1,
# scenes/street_random.yaml, its checkpoint chosen on family 3); these cells fly seeds 20-39 in
# layout family 2. Nothing here was used to choose anything.
# Cells (one zip, crossed with the three policies): right turns 14-20 m wide (the training
# ranges, other layouts), the same ranges turning left (mirror images street.weights never saw),
# and right turns 11 m and 26 m wide (narrower and wider than any trained on). Cross street,
# junction and block heights as trained.
# The paper's street on fresh seeds and other swarm sizes: generalisation_swarm.yaml.
name: generalisation_street
base: ../street.yaml
set:
  scene: ../../scenes/street_random.yaml
  seed: 20
  episodes: 20
  trajectories: true
  scene.random_street.seed: 2
grid:
  policy: [expert, "student:policies/models/street.weights", "student:policies/models/street_random.weights"]
zip:
  - scene.random_street.turn: [right, left, right, right]
    scene.random_street.width: [[14, 20], [14, 20], 11, 26]
