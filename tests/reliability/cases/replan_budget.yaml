# A replanning budget of zero with a strain limit that the body breaks at once: the gas inflates
# the ball by several percent of its edge length, past constraints.max_spring_strain = 0.001, so
# the first segment breaks, its edge is removed, and with planner.max_replans = 0 that is one
# replan too many. `softplan run` must exit 4.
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
  max_replans: 0
simulation:
  dt: 1.0e-3
  max_time: 2.0
constraints:
  max_spring_strain: 0.001
