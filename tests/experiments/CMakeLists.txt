swarmsim_test(test_experiments SOURCES test_cli.cpp LIBS swarmsim_cli)
swarmsim_test(test_throughput SOURCES test_throughput.cpp LIBS swarmsim_throughput)
swarmsim_test(test_sweep SOURCES test_sweep.cpp test_shard.cpp test_collect.cpp LIBS swarmsim_sweep)
