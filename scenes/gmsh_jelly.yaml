# gmsh_jelly: a jelly ball read from a tetrahedral mesh file, scenes/meshes/gmsh_ball.msh (Gmsh
# MSH 4.1, radius 0.25 m, 470 nodes, 1812 tets; made by `gmsh -3 gmsh_ball.geo -format msh4 -o
# gmsh_ball.msh`, the command in scenes/meshes/gmsh_ball.geo), driven around a pillar to its
# goal. Scaled to 0.8: a 0.40 m ball. No gravity.
softplan: 1

world:
  bounds: {min: [-1.5, -1.0, -1.0], max: [1.5, 1.0, 1.0]}
  gravity: [0.0, 0.0, 0.0]

obstacles:
  - {type: sphere, name: pillar, center: [0.0, 0.0, 0.0], radius: 0.15}

body:
  mesh: {type: tet_file, path: meshes/gmsh_ball.msh, scale: 0.8}
  # 34 kg of jelly (density 1000 kg/m^3 over the ball's volume).
  material: {model: neo_hookean, youngs_modulus: 5.0e3, poisson_ratio: 0.4, density: 1000,
             damping: 0.01}
  friction: 0.0

task:
  start: [-0.7, 0.0, 0.0]
  goal: [0.7, 0.0, 0.0]
  goal_tolerance: 0.1

planner:
  type: prm
  clearance: 0.25  # the ball's radius and a little: the path keeps it off the pillar

follower:
  type: hybrid
  speed: 0.5
  force: 60.0

simulation:
  dt: auto
  max_time: 20.0

constraints:
  max_principal_strain: 0.5
  min_element_volume_ratio: 0.2
