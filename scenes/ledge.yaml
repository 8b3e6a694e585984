# ledge: a ball on the floor must get up onto a ledge 0.45 m high under gravity. The point-robot
# path exists (up the face, over the edge), but a follower pushes the body along the path's
# direction with at most follower.force, and a diagonal push that fights gravity with only its
# vertical part leaves the body sliding along the face. The kinodynamic planners search the
# force directly (planner.kinodynamic.max_force, the same 12 N) and find a push that clears the
# edge. docs/planning.md, "Physics in the loop".
softplan: 1

world:
  bounds: {min: [-1.5, 0.0, -0.6], max: [1.5, 1.6, 0.6]}
  gravity: [0.0, -9.81, 0.0]

obstacles:
  - type: plane
    name: floor
    normal: [0, 1, 0]
    offset: 0.0
  - type: box
    name: ledge
    center: [0.9, 0.225, 0.0]
    half_extents: [0.6, 0.225, 0.8]   # top face at y = 0.45, front face at x = 0.3
  # A 40° ramp up the ledge's front: its top face runs from the floor at x = -0.236 to the
  # ledge's edge at (0.3, 0.45).
  - type: box
    name: ramp
    center: [0.0963, 0.1484, 0.0]
    half_extents: [0.35, 0.1, 0.8]
    rotation_deg: [0, 0, 40]

body:
  mesh: {type: icosphere, level: 2, radius: 0.2}
  mass: 1.0
  stiffness: 800.0
  damping: 0.1
  gas_amount: 8.0
  friction: 0.6

task:
  start: [-0.8, 0.26, 0.0]
  goal: [0.9, 0.71, 0.0]
  goal_tolerance: 0.2

planner:
  type: prm
  clearance: 0.05
  kinodynamic:
    max_force: 6.0
    step_duration: 0.1
    max_steps: 5
    max_propagations: 3000

follower:
  type: hybrid
  force: 1.5
  speed: 0.5

simulation:
  dt: auto
  max_time: 20.0

constraints:
  max_spring_strain: 0.5
  min_volume_ratio: 0.5
