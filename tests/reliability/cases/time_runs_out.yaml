# The route is free but simulation.max_time (0.1 s) is far too short to follow it at
# follower.speed 0.5 m/s over 1.2 m: the run must end with exit 6, time_budget.
softplan: 1
world:
  bounds: {min: [-1, -1, -1], max: [1, 1, 1]}
  gravity: [0, 0, 0]
body:
  mesh: {type: icosphere, level: 1, radius: 0.1}
  mass: 0.2
  stiffness: 200.0
  gas_amount: 1.0
task:
  start: [-0.6, 0, 0]
  goal: [0.6, 0, 0]
planner:
  initial_milestones: 50
follower:
  speed: 0.5
simulation:
  dt: 1.0e-3
  max_time: 0.1
