add_library(swarmsim_policies
  baselines.cpp
)
target_link_libraries(swarmsim_policies PUBLIC swarmsim_engine)
