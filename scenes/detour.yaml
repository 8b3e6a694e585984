# detour: a wall with two openings. The short route goes through a small window in the middle
# of the wall (0.24 m tall in z, 0.60 m wide in y): the point robot fits (clearance 0.1 m), but
# a 0.50 m ball would have to flatten to half its diameter and break the strain limit. The long
# route goes round the end of the wall (a 1.0 m opening at z in [1, 2]). Demonstrates replanning
# after a segment breaks a constraint: the run should end at the goal via the long route.
softplan: 1

world:
  bounds: {min: [-2.0, -1.0, -2.0], max: [2.0, 1.0, 2.0]}
  gravity: [0.0, 0.0, 0.0]

obstacles:
  - type: box
    name: wall_left          # z from -2.5 to -0.12
    center: [0.0, 0.0, -1.31]
    half_extents: [0.1, 1.5, 1.19]
  - type: box
    name: wall_right         # z from 0.12 to 1.0
    center: [0.0, 0.0, 0.56]
    half_extents: [0.1, 1.5, 0.44]
  - type: box
    name: window_top         # closes the slot z in (-0.12, 0.12) above y = 0.3
    center: [0.0, 0.9, 0.0]
    half_extents: [0.1, 0.6, 0.12]
  - type: box
    name: window_bottom      # ... and below y = -0.3: the window is |y| < 0.3
    center: [0.0, -0.9, 0.0]
    half_extents: [0.1, 0.6, 0.12]

body:
  mesh: {type: icosphere, level: 3, radius: 0.25}
  mass: 0.5
  stiffness: 500.0
  damping: 0.05
  gas_amount: 5.0

task:
  start: [-1.5, 0.0, 0.0]
  goal: [1.5, 0.0, 0.0]
  goal_tolerance: 0.1

planner:
  type: prm
  clearance: 0.1
  max_replans: 20

follower:
  type: hybrid
  speed: 0.5

simulation:
  dt: 5.0e-4
  max_time: 30.0

constraints:
  max_spring_strain: 0.5
  min_volume_ratio: 0.5
