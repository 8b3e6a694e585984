# follow: path followers (drag, soft constraint, attractor, hybrid) and the stepping loop that
# watches the material constraints. Sees only the Simulator interface.
add_library(softplan_follow STATIC
  follower.cpp
  follow_segment.cpp
  soft_world_watch.cpp
)
target_link_libraries(softplan_follow PUBLIC softplan_sim_core PRIVATE softplan_warnings)
