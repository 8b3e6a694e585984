softplan_add_test(follow_tests
  SOURCES
    follower_registry_test.cpp
    follower_test.cpp
    soft_world_follow_test.cpp
  LIBS softplan_follow)
