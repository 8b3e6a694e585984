# sim_bullet: the btSoftBody backend. Every Bullet header stays inside this folder: the library
# links Bullet PRIVATE (its include dirs enter as SYSTEM through the imported target).
add_library(softplan_sim_bullet STATIC
  bullet_parameters.cpp
  bullet_simulator.cpp
  impact_contacts.cpp
  mesh_contacts.cpp
  soft_contacts.cpp
)
target_link_libraries(softplan_sim_bullet PUBLIC softplan_sim_core
  PRIVATE softplan_warnings PkgConfig::BULLET)

# The calibration behind the link-stiffness mapping (docs/backends.md); built on request only.
add_executable(bullet_calibrate_links EXCLUDE_FROM_ALL calibrate_links.cpp)
target_link_libraries(bullet_calibrate_links PRIVATE softplan_sim_bullet softplan_warnings
  PkgConfig::BULLET)
