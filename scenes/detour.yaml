# detour: a thin wall with two openings. The short route goes through a slot in the middle of the
# wall, 0.20 m tall (z in (-0.1, 0.1)) across the whole world: the point robot fits (clearance
# 0.05 m), but the 0.50 m ball would have to flatten to 40% of its diameter and breaks the strain
# limit. The long route goes round the end of the wall (a 1.0 m opening at z in [1, 2]).
# Demonstrates replanning after a segment breaks a constraint: the run removes the failing
# edges, replans and ends at the goal via the long route.
softplan: 1

world:
  bounds: {min: [-2.0, -0.6, -2.0], max: [2.0, 0.6, 2.0]}
  gravity: [0.0, 0.0, 0.0]

obstacles:
  - type: box
    name: wall_low           # z from -2.5 to -0.1
    center: [0.0, 0.0, -1.3]
    half_extents: [0.05, 1.5, 1.2]
  - type: box
    name: wall_high          # z from 0.1 to 1.0; the slot is z in (-0.1, 0.1)
    center: [0.0, 0.0, 0.55]
    half_extents: [0.05, 1.5, 0.45]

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
  clearance: 0.05
  initial_milestones: 3000
  max_replans: 20

follower:
  type: hybrid
  speed: 0.5

simulation:
  # auto: 0.7 of the stable step estimated from the body (9.28e-4 s), i.e. 6.5e-4 s; bisection
  # finds it stable up to 9.4e-4 s (tests/sim/stable_step_test.cpp).
  dt: auto
  max_time: 30.0

constraints:
  # Measured with the native backend: the free route keeps V/V0 above 0.99 (strain below 2% with
  # the force followers, ~20% when one node is dragged); squeezing through the slot takes V/V0
  # down to ~0.65, so the volume limit is the one the slot breaks.
  max_spring_strain: 0.3
  min_volume_ratio: 0.8
