# plan: the point-robot roadmap (OMPL PRM / PRM* / lazy PRM / RRTConnect) and the kinodynamic
# planners (OMPL control RRT / SST / KPIECE1 over the simulator, kinodynamic.cpp). OMPL is included only
# in roadmap.cpp, kinodynamic.cpp and roadmap_cache.cpp (PlannerDataStorage); the public API (include/softplan/plan) names no OMPL type.
add_library(softplan_plan STATIC
  roadmap.cpp
  planning.cpp
  roadmap_cache.cpp
  kinodynamic.cpp
  planner_registry.cpp
  deformation_cost.cpp
)
target_link_libraries(softplan_plan PUBLIC softplan_scene softplan_sim_core PRIVATE softplan_ompl softplan_warnings)
