# The privileged NMPC expert (issue 4): Ipopt problem, worker pool, policy.
add_library(swarmsim_expert
  nmpc.cpp
  solver_pool.cpp
  expert_policy.cpp
)
target_link_libraries(swarmsim_expert PUBLIC swarmsim_engine swarmsim_policies PRIVATE PkgConfig::IPOPT)
