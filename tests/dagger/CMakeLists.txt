# DAgger (issue 6): mixing rule and demonstration recorder with stubs, HDF5 datasets, a scaled-down training run.
swarmsim_test(test_dagger SOURCES test_mixing.cpp test_dataset.cpp LIBS swarmsim_dagger)
swarmsim_test(test_dagger_train SOURCES test_train.cpp LIBS swarmsim_dagger swarmsim_cli)
