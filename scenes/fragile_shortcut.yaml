# fragile_shortcut: a wall with two doorways. The short one, straight between start and goal, is
# closed by a paper screen (a sheet anchored along its top) whose limits any passage breaks; the
# other, 0.75 m to the side, is open. The run must take the long way round and leave the screen
# unharmed. Remove the screen's `limits` and the short route through it is taken (the screen is
# soft and costs little to push aside). No gravity.
softplan: 1

world:
  bounds: {min: [-2.0, -1.0, -1.2], max: [2.0, 1.0, 1.2]}
  gravity: [0.0, 0.0, 0.0]

obstacles:
  # Wall at x = 0 with doorway A (|y| < 0.4, |z| < 0.4) and doorway B (|y| < 0.4, z in [0.65, 1.2]).
  - {type: box, name: lintel, center: [0.0, 0.72, 0.0], half_extents: [0.1, 0.32, 1.4]}
  - {type: box, name: sill, center: [0.0, -0.72, 0.0], half_extents: [0.1, 0.32, 1.4]}
  - {type: box, name: left_wall, center: [0.0, 0.0, -0.85], half_extents: [0.1, 0.4, 0.45]}
  - {type: box, name: pillar, center: [0.0, 0.0, 0.525], half_extents: [0.1, 0.4, 0.125]}

body:
  mesh: {type: icosphere, level: 3, radius: 0.25}
  mass: 0.5
  stiffness: 500.0
  damping: 0.05
  gas_amount: 5.0

soft_obstacles:
  - name: paper_screen
    mesh: {type: sheet, size: [0.9, 0.9], resolution: 16}
    rotation_deg: [0.0, 90.0, 0.0]
    position: [-0.25, 0.0, 0.0]
    gas_amount: 0.0
    mass: 0.05
    stiffness: 50.0
    damping: 0.02
    anchors:
      - {min: [-0.3, 0.44, -0.5], max: [-0.2, 0.46, 0.5]}
    limits:
      max_spring_strain: 0.02

task:
  start: [-1.2, 0.0, 0.0]
  goal: [1.2, 0.0, 0.0]
  goal_tolerance: 0.1

planner:
  type: prm
  clearance: 0.1

follower:
  type: hybrid
  speed: 0.5

simulation:
  dt: auto
  max_time: 30.0

constraints:
  max_spring_strain: 0.5
  min_volume_ratio: 0.5
