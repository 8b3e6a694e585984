softplan: 1
# The neighbour that must load: an ellipsoid 1.0 x 0.2 x 0.2 m fits a box
# 0.3 x 1.1 x 0.3 m only turned by 90°, which the check allows. Only the notice of the unused
# tolerance is said.
body:
  mesh: {type: ellipsoid, level: 2, radii: [0.5, 0.1, 0.1]}
task:
  start: [-1, 0, 0]
  goal_tolerance: 0.2
  goal_region: {type: box, center: [1, 0, 0], half_extents: [0.15, 0.55, 0.15]}
