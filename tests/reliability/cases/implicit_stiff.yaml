# explode_dt.yaml's stiff body at its 0.01 s step with backward Euler: 160x semi-implicit
# Euler's limit. Newton converges every step without a halved step (the count is sensitive to
# rounding: 0 to 3 for starts within 1e-3 m of this one, and it was 3 before the CG kernels'
# blocked reductions); report.json has the solver's counts.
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
  integrator: implicit_euler
  dt: 0.01
  max_time: 1.0
