# A time step far above the stability limit of semi-implicit Euler: 0.8*sqrt((m/N)/k) =
# 0.8*sqrt((0.1/162)/1e5) = 6.3e-5 s, and dt is 160 times that. The body must blow up within a
# few steps, `softplan run` must exit 5 and report.json must name the step, node and quantity.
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
  dt: 0.01
  max_time: 1.0
