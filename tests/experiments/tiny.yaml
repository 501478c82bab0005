# A 3-second forest episode for the sweep scripts' tests (slurm_test.sh, mpi_test.sh, plot_test.sh).
scene: ../../scenes/forest.yaml
seed: 0
episodes: 1
policy: goal
trajectories: true
sim:
  t_max: 3.0
