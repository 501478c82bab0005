# Tests for policies/ land here.
# test_baselines: the lead's baseline tests (test_baselines.cpp) go here.

# The student network (issue 5).
swarmsim_test(test_student
  SOURCES test_nn_layers.cpp test_nn_network.cpp test_nn_trainer.cpp test_weights.cpp
          test_student_policy.cpp
  LIBS swarmsim_student)
