# Generalisation table, the paper's two scenes on fresh seeds and with other swarm sizes
# (issue 28): the expert, each scene's paper student and its random-scene student, 20 episodes a
# cell on seeds 20-39.
#   swarmsim sweep experiments/studies/generalisation_swarm.yaml --out runs/generalisation_swarm
#   swarmsim collect runs/generalisation_swarm
# Split: every student was trained on seeds 1000+ with 5 drones (the paper students in the
# paper's scenes, the random-scene students in families 1 of scenes/*_random.yaml); Table 1 uses
# seeds 0-19. Nothing here was used to choose anything.
# Cells: the paper's formation of 5 (fresh seeds, the scene as in Table 1), and 3, 8 and 10
# drones drawn per episode in the scene's start area (its random_starts box: 2 m apart in the
# forest, 2.5 m in the street).
name: generalisation_swarm
set:
  seed: 20
  episodes: 20
  trajectories: true
zip:
  - base: [../forest.yaml, ../forest.yaml, ../forest.yaml, ../street.yaml, ../street.yaml, ../street.yaml]
    policy: [expert, "student:policies/models/forest.weights", "student:policies/models/forest_random.weights",
             expert, "student:policies/models/street.weights", "student:policies/models/street_random.weights"]
  - scene.random_starts.count: [5, 3, 8, 10]
    scene.random_starts.enabled: [false, true, true, true]
    scene.per_episode: [false, true, true, true]
