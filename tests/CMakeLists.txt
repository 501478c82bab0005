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

# The fuzz targets' CI smoke (issue 30, tests/fuzz/README.md): tests/fuzz built with clang into
# build/fuzz (a second, instrumented build of the libraries), then every target runs a bounded
# number of inputs from its corpus, so a loader that crashes on a known input fails here.
if(SWARMSIM_FUZZ_SMOKE AND NOT SWARMSIM_FUZZ AND NOT SWARMSIM_SANITIZE)
  find_program(SWARMSIM_CLANG clang)
  find_program(SWARMSIM_CLANGXX clang++)
  if(SWARMSIM_CLANG AND SWARMSIM_CLANGXX)
    include(ExternalProject)
    set(fuzz_build ${CMAKE_BINARY_DIR}/fuzz)
    if(CMAKE_GENERATOR MATCHES "Makefiles")
      set(fuzz_build_command $(MAKE) swarmsim_fuzzers)  # shares the outer make's job slots
    else()
      set(fuzz_build_command ${CMAKE_COMMAND} --build . --target swarmsim_fuzzers)
    endif()
    ExternalProject_Add(swarmsim_fuzz
      SOURCE_DIR ${SWARMSIM_ROOT}
      BINARY_DIR ${fuzz_build}
      # -O0 with line tables: the smoke runs a bounded set of inputs, so this build's compile time
      # (about half of -O2 -g's) matters more than its speed; ASan reports still name lines.
      CMAKE_ARGS -DCMAKE_BUILD_TYPE=None "-DCMAKE_C_FLAGS=-O0 -gline-tables-only"
                 "-DCMAKE_CXX_FLAGS=-O0 -gline-tables-only" -DCMAKE_C_COMPILER=${SWARMSIM_CLANG}
                 -DCMAKE_CXX_COMPILER=${SWARMSIM_CLANGXX} -DSWARMSIM_FUZZ=ON -DSWARMSIM_BUILD_TESTS=OFF
                 -DSWARMSIM_BUILD_BENCH=OFF -DSWARMSIM_WITH_MPI=OFF
      BUILD_COMMAND ${fuzz_build_command}
      BUILD_ALWAYS ON
      INSTALL_COMMAND "")
    include(${CMAKE_CURRENT_SOURCE_DIR}/fuzz/targets.cmake)
    foreach(t IN LISTS SWARMSIM_FUZZ_TARGETS)
      add_test(NAME fuzz_smoke_${t}
               COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/smoke.sh ${fuzz_build}/tests/fuzz ${t}
                       ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${t} ${CMAKE_CURRENT_BINARY_DIR}/fuzz_smoke/${t})
      set_tests_properties(fuzz_smoke_${t} PROPERTIES TIMEOUT 300)
    endforeach()
  else()
    message(STATUS "clang not found: the fuzz smoke tests (tests/fuzz) are not built")
  endif()
endif()
