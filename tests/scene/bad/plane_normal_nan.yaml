softplan: 1
obstacles:
  - {type: plane, normal: [.nan, 1, 0]}
