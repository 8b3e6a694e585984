# explode_dt.yaml's body at 3x its stable step (semi-implicit Euler, dt: auto would take
# 3.9e-5 s here), with simulation.recovery_halvings: the run goes back to its last checkpoint at
# half the step until it is stable, finishes max_time and says so (docs/simulator.md, "Recovery").
softplan: 1
world:
  bounds: {min: [-2, -0.5, -2], max: [2, 3, 2]}
obstacles:
  - {type: plane, name: floor, normal: [0, 1, 0], offset: 0.0}
body:
  mesh: {type: icosphere, level: 2, radius: 0.3}
  position: [0, 1, 0]
  mass: 0.1
  stiffness: 1.0e5
  gas_amount: 5.0
simulation:
  dt: 1.7e-4
  max_time: 0.05
  recovery_halvings: 3
