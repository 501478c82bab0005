add_library(swarmsim_cli
  experiment.cpp
  runner.cpp
  policy_factory.cpp
  results.cpp
  cmd_run.cpp
  cmd_render.cpp
  png.cpp
)
target_link_libraries(swarmsim_cli PUBLIC swarmsim_engine swarmsim_scenes swarmsim_policies
  swarmsim_expert
  CLI11::CLI11 nlohmann_json::nlohmann_json PNG::PNG)

# Step throughput (issue 8): `swarmsim bench` and bench/bench_step.
add_library(swarmsim_throughput throughput.cpp cmd_bench.cpp)
target_link_libraries(swarmsim_throughput PUBLIC swarmsim_cli swarmsim_student)

add_executable(swarmsim main.cpp)
target_link_libraries(swarmsim PRIVATE swarmsim_cli swarmsim_throughput)
