# slow_gap: the narrow_gap slit (0.36 m for a 0.5 m ball) with a tight strain limit. Squeezed
# slowly, the gas has time to push the body long and its springs stay within 0.25; dragged at
# 2 m/s (follower.type drag) the leading node runs ahead of the body and the springs behind it
# overstretch, so every try through the slit breaks the limit. The kinodynamic planners search
# forces of at most 6 N and find a slower pass. docs/planning.md, "Physics in the loop".
softplan: 1

world:
  bounds: {min: [-1.5, -1.0, -1.0], max: [1.5, 1.0, 1.0]}
  gravity: [0.0, 0.0, 0.0]

obstacles:
  - type: box
    name: lower_slab
    center: [0.0, -0.69, 0.0]    # top face at y = -0.18
    half_extents: [0.1, 0.51, 1.2]
  - type: box
    name: upper_slab
    center: [0.0, 0.69, 0.0]     # bottom face at y = +0.18
    half_extents: [0.1, 0.51, 1.2]

body:
  mesh: {type: icosphere, level: 2, radius: 0.25}
  mass: 0.5
  stiffness: 500.0
  damping: 0.05
  gas_amount: 5.0

task:
  start: [-0.8, 0.0, 0.0]
  goal: [0.8, 0.0, 0.0]
  goal_tolerance: 0.2

planner:
  type: prm
  clearance: 0.1
  kinodynamic:
    max_force: 6.0
    step_duration: 0.1
    max_steps: 5
    max_propagations: 3000

follower:
  type: drag
  speed: 2.0

simulation:
  dt: auto
  max_time: 20.0

constraints:
  max_spring_strain: 0.25
  min_volume_ratio: 0.5
