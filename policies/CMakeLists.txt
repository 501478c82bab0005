add_library(swarmsim_policies
  baselines.cpp
)
target_link_libraries(swarmsim_policies PUBLIC swarmsim_engine)

# The student network (issue 5): Eigen layers with backward passes, training, weight files,
# the student Policy; the RL actor (issue 27) shares its encoder and file helpers. Eigen's own threading is off: parallelism is ours, over fixed tasks.
add_library(swarmsim_student
  binary_file.cpp
  encoder.cpp
  features.cpp
  nn/layers.cpp
  nn/network.cpp
  nn/sample.cpp
  nn/trainer.cpp
  rl_actor.cpp
  student.cpp
  weights.cpp
)
target_link_libraries(swarmsim_student
  PUBLIC swarmsim_engine Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE PkgConfig::XXHASH)
target_compile_definitions(swarmsim_student PUBLIC EIGEN_DONT_PARALLELIZE)
