swarmsim_test(test_nmpc SOURCES test_nmpc.cpp LIBS swarmsim_expert)
swarmsim_test(test_solver_pool SOURCES test_solver_pool.cpp LIBS swarmsim_expert)
swarmsim_test(test_expert_policy SOURCES test_expert_policy.cpp
  LIBS swarmsim_expert swarmsim_scenes)
