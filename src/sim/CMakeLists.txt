# sim_core: the backend-independent model, state and monitor. Each backend is its own library;
# softplan_sim (the factory) links them all.
add_library(softplan_sim_core STATIC
  soft_body_model.cpp
  material_monitor.cpp
  snapshot_check.cpp
  body_goal.cpp
  body_forces.cpp
  measured_step.cpp
  unstable_status.cpp
  soft_penetration.cpp
  element_strain.cpp
  worker_pool.cpp
)
find_package(Threads REQUIRED)
target_link_libraries(softplan_sim_core PUBLIC softplan_scene Threads::Threads PRIVATE softplan_warnings Eigen3::Eigen)
target_include_directories(softplan_sim_core PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>)

add_subdirectory(native)
add_subdirectory(bullet)

add_library(softplan_sim STATIC simulator_factory.cpp)
target_link_libraries(softplan_sim PUBLIC softplan_sim_core
  PRIVATE softplan_warnings softplan_sim_native softplan_sim_bullet)
