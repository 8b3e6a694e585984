# long_tunnel_trap: the ball starts inside a closed cubic room (outer [-0.8, 0.8]^3, walls 0.1 m,
# inner [-0.7, 0.7]^3) whose only exit is a long square tunnel along +x: inner section
# |y| < 0.2, |z| < 0.2 (0.40 m, narrower than the 0.50 m ball), walls 0.1 m, from its mouth inside
# the room at x = 0.3 to its far end at x = 2.3 (2.0 m long). The goal is outside, 0.6 m beyond
# the exit. The point robot (clearance 0.1 m) has a 0.20 m square passage 2.0 m long: a harder
# narrow passage than bug_trap's 0.2 m x 0.5 m one. Boxes only (no mesh). No gravity.
softplan: 1

world:
  bounds: {min: [-1.0, -1.0, -1.0], max: [3.3, 1.0, 1.0]}
  gravity: [0.0, 0.0, 0.0]

obstacles:
  # the room: five closed walls and the +x wall with a 0.40 m square hole
  - {type: box, name: wall_minus_x, center: [-0.75, 0.0, 0.0], half_extents: [0.05, 0.8, 0.8]}
  - {type: box, name: wall_minus_y, center: [0.0, -0.75, 0.0], half_extents: [0.8, 0.05, 0.8]}
  - {type: box, name: wall_plus_y, center: [0.0, 0.75, 0.0], half_extents: [0.8, 0.05, 0.8]}
  - {type: box, name: wall_minus_z, center: [0.0, 0.0, -0.75], half_extents: [0.8, 0.8, 0.05]}
  - {type: box, name: wall_plus_z, center: [0.0, 0.0, 0.75], half_extents: [0.8, 0.8, 0.05]}
  - {type: box, name: exit_wall_minus_y, center: [0.75, -0.500, 0.0], half_extents: [0.05, 0.300, 0.8]}
  - {type: box, name: exit_wall_plus_y, center: [0.75, 0.500, 0.0], half_extents: [0.05, 0.300, 0.8]}
  - {type: box, name: exit_wall_minus_z, center: [0.75, 0.0, -0.500], half_extents: [0.05, 0.2, 0.300]}
  - {type: box, name: exit_wall_plus_z, center: [0.75, 0.0, 0.500], half_extents: [0.05, 0.2, 0.300]}
  # the tunnel: four walls from x = 0.3 to x = 2.3
  - {type: box, name: tunnel_minus_y, center: [1.30, -0.250, 0.0], half_extents: [1.00, 0.05, 0.30000000000000004]}
  - {type: box, name: tunnel_plus_y, center: [1.30, 0.250, 0.0], half_extents: [1.00, 0.05, 0.30000000000000004]}
  - {type: box, name: tunnel_minus_z, center: [1.30, 0.0, -0.250], half_extents: [1.00, 0.2, 0.05]}
  - {type: box, name: tunnel_plus_z, center: [1.30, 0.0, 0.250], half_extents: [1.00, 0.2, 0.05]}

body:
  mesh: {type: icosphere, level: 3, radius: 0.25}   # 642 nodes, rest diameter 0.5 m
  mass: 0.5
  stiffness: 500.0
  damping: 0.05
  gas_amount: 5.0

task:
  start: [-0.3, -0.3, 0.3]
  goal: [2.9, 0.0, 0.0]
  goal_tolerance: 0.1

planner:
  # every other key at its default: the default planner must connect this trap (docs/planning.md,
  # "The default planner")
  clearance: 0.1

follower:
  type: hybrid
  speed: 0.5

simulation:
  dt: auto   # 0.7 of the stable step estimated from the body, as in bug_trap
  max_time: 40.0

constraints:
  max_spring_strain: 0.5
  min_volume_ratio: 0.5
