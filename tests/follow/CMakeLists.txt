softplan_add_test(follow_tests
  SOURCES
    follower_test.cpp
  LIBS softplan_follow)
