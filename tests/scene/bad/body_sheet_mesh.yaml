softplan: 1
body:
  mesh: {type: sheet, size: [1, 1], resolution: 4}
