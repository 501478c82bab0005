# The fuzz targets (tests/fuzz/fuzz_<name>.cpp), shared by this build and the CI smoke in
# tests/CMakeLists.txt; `yaml` marks the ones given the dictionary of config keys.
set(SWARMSIM_FUZZ_TARGETS experiment scene sweep weights rl_actor dataset checkpoint collect)
set(SWARMSIM_FUZZ_YAML_TARGETS experiment scene sweep checkpoint collect)
