# plan: the point-robot roadmap (OMPL PRM / PRM* / lazy PRM / RRTConnect). OMPL is included only
# in roadmap.cpp and roadmap_cache.cpp (PlannerDataStorage); the public API (include/softplan/plan) names no OMPL type.
add_library(softplan_plan STATIC
  roadmap.cpp
  planning.cpp
  roadmap_cache.cpp
)
target_link_libraries(softplan_plan PUBLIC softplan_scene PRIVATE softplan_ompl softplan_warnings)
