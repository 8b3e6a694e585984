softplan: 1
obstacles:
  - {type: plane, normal: [1, 1, 1], point: [1.7e308, 1.7e308, 1.7e308]}
