# The same throw at a mesh obstacle: a closed 2 cm slab of 12 triangles (slab_2cm.obj),
# whose contacts are swept by the backend itself (docs/backends.md, "Mesh obstacles").
softplan: 1
world:
  bounds: {min: [-2, -2, -2], max: [2, 2, 2]}
  gravity: [0, 0, 0]
obstacles:
  - {type: mesh, name: slab, path: slab_2cm.obj}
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
