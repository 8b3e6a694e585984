softplan: 1
body:
  mass: -2
  stiffnes: 10
simulation:
  dt: 0
  integrator: leapfrog
render:
  width: 0
