add_library(swarmsim_cli
  experiment.cpp
  runner.cpp
  policy_factory.cpp
  results.cpp
  resources.cpp
  cmd_run.cpp
  cmd_render.cpp
  cmd_video.cpp
  draw.cpp
  png.cpp
  video.cpp
)
target_link_libraries(swarmsim_cli PUBLIC swarmsim_engine swarmsim_scenes swarmsim_policies
  swarmsim_expert swarmsim_student
  CLI11::CLI11 nlohmann_json::nlohmann_json PNG::PNG)

# Step throughput (issue 8): `swarmsim bench` and bench/bench_step.
add_library(swarmsim_throughput throughput.cpp cmd_bench.cpp)
target_link_libraries(swarmsim_throughput PUBLIC swarmsim_cli swarmsim_student)

add_executable(swarmsim main.cpp)
target_link_libraries(swarmsim PRIVATE swarmsim_cli swarmsim_throughput)

# Sweeps, sharding over Slurm arrays and MPI ranks, collect and verify (issue 7).
add_library(swarmsim_sweep sweep.cpp shard.cpp slurm.cpp collect.cpp cmd_sweep.cpp cmd_collect.cpp cmd_verify.cpp)
target_link_libraries(swarmsim_sweep PUBLIC swarmsim_cli)
if(SWARMSIM_WITH_MPI)
  target_link_libraries(swarmsim_sweep PUBLIC MPI::MPI_CXX)
  target_compile_definitions(swarmsim_sweep PRIVATE SWARMSIM_WITH_MPI)
endif()
target_link_libraries(swarmsim PRIVATE swarmsim_sweep)

# DAgger training (issue 6): `swarmsim train`.
add_library(swarmsim_train cmd_train.cpp)
target_link_libraries(swarmsim_train PUBLIC swarmsim_cli swarmsim_dagger)
target_link_libraries(swarmsim PRIVATE swarmsim_train)
