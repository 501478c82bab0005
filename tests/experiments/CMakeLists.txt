swarmsim_test(test_experiments SOURCES test_cli.cpp LIBS swarmsim_cli)
