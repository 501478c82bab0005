add_library(swarmsim_engine
  batch.cpp
  atomic_file.cpp
  config_io.cpp
  data.cpp
  detector.cpp
  digest.cpp
  dynamics.cpp
  failure.cpp
  metrics.cpp
  model.cpp
  obstacles.cpp
  perception.cpp
  render.cpp
  reward.cpp
  rollout.cpp
  sensor_faults.cpp
  step.cpp
  timers.cpp
  wind.cpp
  world.cpp
)
target_include_directories(swarmsim_engine PUBLIC ${SWARMSIM_ROOT})
target_link_libraries(swarmsim_engine
  PUBLIC Eigen3::Eigen yaml-cpp OpenMP::OpenMP_CXX
  PRIVATE embree SUNDIALS::cvode SUNDIALS::nvecserial PkgConfig::XXHASH)
