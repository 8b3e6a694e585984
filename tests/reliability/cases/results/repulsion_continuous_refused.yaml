# Swept contacts have no meaning for a repulsion force; asking for both is
# refused rather than silently ignored.
softplan: 1
world:
  bounds: {min: [-2, -3, -2], max: [2, 2, 2]}
obstacles:
  - {type: box, name: thin_box, center: [0, 0, 0], half_extents: [1.0, 0.01, 1.0]}
body:
  mesh: {type: icosphere, level: 2, radius: 0.25}
  position: [0, 0.6, 0]
simulation:
  contact_mode: repulsion
  continuous_contacts: true
  max_time: 0.1
