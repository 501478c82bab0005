# Tests for policies/ land here.
# test_baselines: the lead's baseline tests (test_baselines.cpp) go here.

# The student network (issue 5).
swarmsim_test(test_student
  SOURCES test_nn_layers.cpp test_nn_network.cpp test_nn_sample.cpp test_nn_trainer.cpp test_weights.cpp
          test_student_policy.cpp
  LIBS swarmsim_student PkgConfig::XXHASH)

# The RL actor (issue 27): its feature vector, files and Policy.
swarmsim_test(test_rl_actor
  SOURCES test_features.cpp test_rl_actor.cpp
  LIBS swarmsim_student PkgConfig::XXHASH)

# The same network in PyTorch (policies/tools/torch_crosscheck.py): outputs and gradients on the
# same weights and inputs. SKIPPED (exit 77) when torch is not importable.
add_executable(student_crosscheck_dump crosscheck_dump.cpp)
target_link_libraries(student_crosscheck_dump PRIVATE swarmsim_student)
if(Python3_EXECUTABLE)
  add_test(NAME student_torch_crosscheck
           COMMAND ${Python3_EXECUTABLE} ${SWARMSIM_ROOT}/policies/tools/torch_crosscheck.py
                   --dump $<TARGET_FILE:student_crosscheck_dump>)
  set_tests_properties(student_torch_crosscheck PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
endif()
