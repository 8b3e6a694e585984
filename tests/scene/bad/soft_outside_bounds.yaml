softplan: 1
world:
  bounds: {min: [-2, -2, -2], max: [2, 2, 2]}
body: {position: [-1, 0, 0]}
soft_obstacles:
  - name: organ
    mesh: {type: ellipsoid, radii: [1, 0.5, 0.5]}
    position: [1.5, 0, 0]
