# sliding_door: the only way through a wall is a 0.6 m square opening, and a door slides across it:
# closed until 3 s, open from 3.5 s to 8 s, closed again after 8.5 s (keyframes). The roadmap
# is planned around the static wall; the door moves on the simulator's clock. With
# planner.moving_obstacles: wait the body holds at the milestone before the door until the way
# is predicted clear, then goes through; with `replan` it takes the blocked edge out for
# planner.wait_time and plans around it. docs/planning.md, "Moving obstacles".
softplan: 1

world:
  bounds: {min: [-1.5, -1.0, -1.0], max: [1.5, 1.0, 1.0]}
  gravity: [0.0, 0.0, 0.0]

obstacles:
  - {type: box, name: wall_top, center: [0, 0.75, 0.2], half_extents: [0.05, 0.45, 1.4]}
  - {type: box, name: wall_bottom, center: [0, -0.75, 0.2], half_extents: [0.05, 0.45, 1.4]}
  - {type: box, name: wall_left, center: [0, 0, -0.75], half_extents: [0.05, 0.3, 0.45]}
  - {type: box, name: wall_right, center: [0, 0, 0.95], half_extents: [0.05, 0.3, 0.65]}
  - type: box
    name: door
    center: [0, 0, 0]
    half_extents: [0.04, 0.32, 0.32]
    motion:
      type: keyframes
      times: [0.0, 3.0, 3.5, 8.0, 8.5]
      offsets: [[0, 0, 0], [0, 0, 0], [0, 0, 1.0], [0, 0, 1.0], [0, 0, 0]]

body:
  mesh: {type: icosphere, level: 2, radius: 0.2}
  mass: 0.5
  stiffness: 400.0
  damping: 0.05
  gas_amount: 4.0

task:
  start: [-1.0, 0.0, 0.0]
  goal: [1.0, 0.0, 0.0]
  goal_tolerance: 0.15

planner:
  type: prm
  clearance: 0.05
  moving_obstacles: wait
  wait_time: 5.0
  kinodynamic:       # the kinodynamic planners plan in time: the door is part of the simulation
    max_force: 3.0
    step_duration: 0.1
    max_steps: 10
    max_propagations: 4000

follower:
  type: hybrid
  speed: 0.5

simulation:
  dt: auto
  max_time: 20.0

constraints:
  max_spring_strain: 0.5
  min_volume_ratio: 0.5

render:
  camera: {position: [-3.2, 1.2, 2.2], target: [0.0, 0.0, 0.3]}
