softplan: 1
constraints:
  max_principal_strain: -0.1
  min_element_volume_ratio: 1.0
