# Table 1 of the paper: every policy in both scenes, 20 episodes each (seeds 0-19), one cell
# per (scene, policy). The student cells need the trained weights policies/models/<scene>.weights
# (from `swarmsim train`), and the random-scene students' policies/models/<scene>_random.weights
# (issue 28: trained on scenes drawn per episode, experiments/dagger_<scene>_random.yaml); until a
# weight file exists its cell fails with a message and the rest run.
#   swarmsim sweep experiments/table1.yaml --out results/table1
#   swarmsim sweep experiments/table1.yaml --out results/table1 --cells '^(?!.*student)'  # without the student
#   swarmsim collect results/table1
name: table1
set:
  seed: 0
  episodes: 20
  trajectories: true
zip:
  base: [forest.yaml, forest.yaml, forest.yaml, forest.yaml, forest.yaml,
         street.yaml, street.yaml, street.yaml, street.yaml, street.yaml]
  policy: [expert, "student:policies/models/forest.weights", "student:policies/models/forest_random.weights",
           flocking, goal,
           expert, "student:policies/models/street.weights", "student:policies/models/street_random.weights",
           flocking, goal]
