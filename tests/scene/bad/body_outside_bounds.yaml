softplan: 1
world:
  bounds: {min: [-1, -1, -1], max: [1, 1, 1]}
body:
  mesh: {type: icosphere, level: 1, radius: 0.5}
  position: [0, 0.8, 0]
