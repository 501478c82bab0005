# libFuzzer targets for every input swarmsim reads (issue 30; README.md here). Built only with
# -DSWARMSIM_FUZZ=ON and clang, which instruments the whole build (ASan + UBSan + coverage).
include(${CMAKE_CURRENT_SOURCE_DIR}/targets.cmake)

foreach(t IN LISTS SWARMSIM_FUZZ_TARGETS)
  add_executable(fuzz_${t} fuzz_${t}.cpp)
  target_link_libraries(fuzz_${t} PRIVATE swarmsim_sweep swarmsim_dagger PkgConfig::XXHASH)
  target_compile_definitions(fuzz_${t} PRIVATE SWARMSIM_SOURCE_DIR="${SWARMSIM_ROOT}")
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()
list(TRANSFORM SWARMSIM_FUZZ_TARGETS PREPEND fuzz_ OUTPUT_VARIABLE fuzz_executables)
add_custom_target(swarmsim_fuzzers DEPENDS ${fuzz_executables})

# Seed corpora: the committed files of each kind, plus tests/fuzz/corpus/<target>/ (seeds no
# committed file provides, and every regression input the campaigns found).
set(seeds ${CMAKE_CURRENT_BINARY_DIR}/seeds)
file(REMOVE_RECURSE ${seeds})
file(GLOB experiment_seeds ${SWARMSIM_ROOT}/experiments/street*.yaml ${SWARMSIM_ROOT}/experiments/forest*.yaml
     ${SWARMSIM_ROOT}/tests/experiments/tiny.yaml)
file(GLOB scene_seeds ${SWARMSIM_ROOT}/scenes/*.yaml)
file(GLOB rl_actor_seeds ${SWARMSIM_ROOT}/policies/models/rl_*.bin)
set(sweep_seeds ${SWARMSIM_ROOT}/experiments/table1.yaml ${SWARMSIM_ROOT}/experiments/fov_study.yaml
    ${SWARMSIM_ROOT}/tests/experiments/tiny_sweep.yaml)
foreach(t IN LISTS SWARMSIM_FUZZ_TARGETS)
  file(MAKE_DIRECTORY ${seeds}/${t})
  if(DEFINED ${t}_seeds)
    file(COPY ${${t}_seeds} DESTINATION ${seeds}/${t})
  endif()
endforeach()

# The YAML dictionary: every key a config struct's visit() names, and the enum spellings.
file(GLOB_RECURSE config_headers ${SWARMSIM_ROOT}/engine/*.hpp ${SWARMSIM_ROOT}/policies/*.hpp
     ${SWARMSIM_ROOT}/expert/*.hpp ${SWARMSIM_ROOT}/dagger/*.hpp ${SWARMSIM_ROOT}/experiments/*.hpp)
set(dict "")
foreach(h IN LISTS config_headers)
  file(STRINGS ${h} lines REGEX "v\\(\"[a-z_0-9]+\"|\\{\"[a-z_0-9.]+\"(, \"[a-z_0-9.]+\")*\\}")
  foreach(line IN LISTS lines)
    string(REGEX MATCHALL "\"[a-z_0-9.]+\"" words "${line}")
    foreach(w IN LISTS words)
      string(APPEND dict "${w}\n")
    endforeach()
  endforeach()
endforeach()
string(APPEND dict "\"base:\"\n\"set:\"\n\"grid:\"\n\"zip:\"\n\"range(\"\n\"scene:\"\n\": \"\n\"- \"\n\"[\"\n\"]\"\n\"{\"\n\"}\"\n\"student:\"\n\"=\"\n")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/yaml.dict "${dict}")
