# A 162-node ball (k 100 N/m, nRT 10 J) thrown at 50 m/s (8 cm a step at dt 1/600 s) at a
# 2 cm box on Bullet. Bullet's contact solve used to throw the front of the body back at up to its
# own speed, into the oncoming rear: the body turned inside out (unstable, V/V0 < 0 in step 7).
softplan: 1
world:
  bounds: {min: [-2, -2, -2], max: [2, 2, 2]}
  gravity: [0, 0, 0]
obstacles:
  - {type: box, name: slab, center: [0, 0, 0], half_extents: [0.01, 0.5, 0.5]}
body:
  mesh: {type: icosphere, level: 2, radius: 0.17}
  position: [-0.5, 0, 0]
  velocity: [50, 0, 0]
  stiffness: 100
simulation:
  backend: bullet
  dt: 1.6666666666666667e-3
  max_time: 0.05
  max_speed: 1000
