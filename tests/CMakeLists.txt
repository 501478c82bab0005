include(GoogleTest)

# swarmsim_test(NAME SOURCES... LIBS ...): one GoogleTest binary registered test by test.
function(swarmsim_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE SWARMSIM_SOURCE_DIR="${SWARMSIM_ROOT}"
                                             SWARMSIM_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(engine)
add_subdirectory(scenes)
add_subdirectory(policies)
add_subdirectory(expert)
add_subdirectory(dagger)
add_subdirectory(experiments)
