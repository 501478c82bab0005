swarmsim_test(test_engine
  SOURCES test_config_io.cpp test_rng.cpp test_obstacles.cpp test_reward.cpp test_rollout.cpp test_step.cpp test_metrics.cpp test_world.cpp
  LIBS swarmsim_engine swarmsim_scenes)
swarmsim_test(test_render SOURCES test_render.cpp test_footprint.cpp LIBS swarmsim_engine swarmsim_scenes)
swarmsim_test(test_dynamics SOURCES test_dynamics.cpp LIBS swarmsim_engine)
swarmsim_test(test_perturbations SOURCES test_perturbations.cpp LIBS swarmsim_engine)
