# Table 1 of the paper: every policy in both scenes, 20 episodes each (seeds 0-19), one cell
# per (scene, policy). The student cells need the trained weights policies/models/<scene>.weights
# (from `swarmsim train`); until they exist those two cells fail with a message and the rest run.
#   swarmsim sweep experiments/table1.yaml --out results/table1
#   swarmsim sweep experiments/table1.yaml --out results/table1 --cells '^(?!.*student)'  # without the student
#   swarmsim collect results/table1
name: table1
set:
  seed: 0
  episodes: 20
  trajectories: true
zip:
  base: [forest.yaml, forest.yaml, forest.yaml, forest.yaml,
         street.yaml, street.yaml, street.yaml, street.yaml]
  policy: [expert, "student:policies/models/forest.weights", flocking, goal,
           expert, "student:policies/models/street.weights", flocking, goal]
