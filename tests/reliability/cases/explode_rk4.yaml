# RK4 has a larger stability region than semi-implicit Euler, but not 100 times larger: the same
# stiff ball (limit ~6.3e-5 s for semi-implicit Euler) at dt = 5e-3 must still be caught. Exit 5.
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
  integrator: rk4
  dt: 5.0e-3
  max_time: 1.0
