add_library(swarmsim_scenes scene_loader.cpp scene_draw.cpp random_forest.cpp random_street.cpp random_starts.cpp)
target_link_libraries(swarmsim_scenes PUBLIC swarmsim_engine)
