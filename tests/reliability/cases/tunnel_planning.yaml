# A planning run whose body tunnels: the ball starts flying down at 50 m/s at a 4 mm floor slab
# (native backend, swept contacts off), off the planned path. The step in which nodes pass
# through fails the segment like a broken limit (removed_edges[].constraint: tunnelled); with
# planner.max_replans 0 the run ends replan_budget (exit 4).
softplan: 1
world:
  bounds: {min: [-1.5, -1, -1], max: [1.5, 1, 1]}
  gravity: [0, 0, 0]
obstacles:
  - {type: box, name: thin_floor, center: [0, -0.45, 0], half_extents: [2.5, 0.002, 1.5]}
body:
  mesh: {type: icosphere, level: 2, radius: 0.25}
  mass: 0.5
  stiffness: 500
  gas_amount: 5
  velocity: [0, -50, 0]
task:
  start: [-1.2, 0, 0]
  goal: [1.2, 0, 0]
planner:
  initial_milestones: 50
  max_replans: 0
simulation:
  dt: 1.0e-3
  max_time: 2.0
  continuous_contacts: false
