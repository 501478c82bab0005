swarmsim_test(test_scenes SOURCES test_scene_loader.cpp LIBS swarmsim_scenes)
