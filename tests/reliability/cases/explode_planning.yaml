# A planning run whose time step is far above the stability limit (as in explode_dt.yaml): the
# body blows up on the first segment, the planning loop stops with outcome `unstable`, exit 5, and
# the report names the step, node and quantity like a free run's.
softplan: 1
world:
  bounds: {min: [-1, -1, -1], max: [1, 1, 1]}
  gravity: [0, 0, 0]
body:
  mesh: {type: icosphere, level: 2, radius: 0.1}
  mass: 0.1
  stiffness: 1.0e5
  gas_amount: 1.0
task:
  start: [-0.6, 0, 0]
  goal: [0.6, 0, 0]
planner:
  initial_milestones: 50
simulation:
  dt: 0.01
  max_time: 2.0
