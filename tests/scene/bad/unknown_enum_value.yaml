softplan: 1
body:
  volume_method: exactly
