# The DAgger recorder, datasets and training loop (issue 6).
add_library(swarmsim_dagger
  mixing.cpp
  recorder.cpp
  dataset.cpp
  training_loop.cpp
)
target_include_directories(swarmsim_dagger PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(swarmsim_dagger
  PUBLIC swarmsim_engine swarmsim_expert swarmsim_student
  PRIVATE ${HDF5_C_LIBRARIES} PkgConfig::XXHASH yaml-cpp)
