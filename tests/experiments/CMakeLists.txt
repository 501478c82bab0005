swarmsim_test(test_experiments SOURCES test_cli.cpp LIBS swarmsim_cli)
swarmsim_test(test_throughput SOURCES test_throughput.cpp LIBS swarmsim_throughput)
swarmsim_test(test_sweep SOURCES test_sweep.cpp test_shard.cpp test_collect.cpp LIBS swarmsim_sweep)
# Sweep scripts (issue 7): a real single-node Slurm array, a 2-rank mpirun sweep, plot.py's PNGs.
add_test(NAME slurm_sweep COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:swarmsim>
         ${SWARMSIM_ROOT} ${CMAKE_CURRENT_BINARY_DIR}/slurm_sweep)
set_tests_properties(slurm_sweep PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 RUN_SERIAL TRUE)
if(SWARMSIM_WITH_MPI)
  add_test(NAME mpi_sweep COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mpi_test.sh $<TARGET_FILE:swarmsim>
           ${SWARMSIM_ROOT} ${CMAKE_CURRENT_BINARY_DIR}/mpi_sweep)
  set_tests_properties(mpi_sweep PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  if(SWARMSIM_SANITIZE)
    # Open MPI keeps allocations past MPI_Finalize in plugins it has unloaded by the time
    # LeakSanitizer reports, so they cannot be suppressed by name; ASan's other checks stay on.
    set_tests_properties(mpi_sweep PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  endif()
endif()
if(Python3_EXECUTABLE)
  add_test(NAME plot_py COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/plot_test.sh $<TARGET_FILE:swarmsim>
           ${SWARMSIM_ROOT} ${CMAKE_CURRENT_BINARY_DIR}/plot_py ${Python3_EXECUTABLE})
  set_tests_properties(plot_py PROPERTIES TIMEOUT 300)
endif()
# Crash safety (issue 30): SIGKILL at 20 random points into eval, sweep, train and collect, reruns
# with equal digests, and a full disk (ulimit -f); kill_test.py --kills 200 is the longer campaign.
if(Python3_EXECUTABLE)
  add_test(NAME kill_test COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/kill_test.py
           $<TARGET_FILE:swarmsim> ${SWARMSIM_ROOT} ${CMAKE_CURRENT_BINARY_DIR}/kill_test)
  set_tests_properties(kill_test PROPERTIES TIMEOUT 900)
  if(SWARMSIM_SANITIZE)
    # `sweep` starts Open MPI, whose unloaded plugins' allocations LeakSanitizer reports (see mpi_sweep).
    set_tests_properties(kill_test PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  endif()
endif()
# Pinned episode digests (issue 23): a change of behaviour fails here, not in a commit message.
swarmsim_test(test_golden_digests SOURCES test_golden_digests.cpp LIBS swarmsim_throughput swarmsim_dagger)
# `swarmsim video` (issue 29): a 2 s episode at 64 px, its frame count and duration checked with ffprobe.
add_test(NAME video_mp4 COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/video_test.sh $<TARGET_FILE:swarmsim>
         ${SWARMSIM_ROOT} ${CMAKE_CURRENT_BINARY_DIR}/video_mp4)
set_tests_properties(video_mp4 PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
