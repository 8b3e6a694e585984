# explode_dt.yaml with the speed and volume guards pushed to 1e300: the blow-up is then caught
# by the volume check (the surface turns inside out: V/V0 < 0 in step 2) rather than the speed
# guard. Exit 5, and the report names the quantity volume_ratio.
softplan: 1
world:
  bounds: {min: [-2, -0.5, -2], max: [2, 3, 2]}
obstacles:
  - {type: plane, name: floor, normal: [0, 1, 0], offset: 0.0}
body:
  mesh: {type: icosphere, level: 2, radius: 0.3}
  position: [0, 1, 0]
  mass: 0.1
  stiffness: 1.0e5
  gas_amount: 5.0
simulation:
  dt: 0.01
  max_time: 1.0
  max_speed: 1.0e300
  max_volume_ratio: 1.0e300
