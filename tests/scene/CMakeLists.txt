# scene_loader_test.cpp: the strict loader (and the shipped scenes, and the bad-scene manifest
# bad/cases.txt). obstacle_field_test.cpp belongs to the ObstacleField work.
set(_scene_test_sources scene_loader_test.cpp)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/obstacle_field_test.cpp)
  list(APPEND _scene_test_sources obstacle_field_test.cpp)
endif()
softplan_add_test(scene_tests SOURCES ${_scene_test_sources} LIBS softplan_scene)
