# Far too much gas for springs this soft: at equilibrium 3 nRT = sum k (L - L0) L (the virial
# identity, docs/simulator.md) would need edges about five times their rest length (V/V0 ~ 125), so V/V0 passes the
# simulation.max_volume_ratio guard (100) while the body inflates. Exit 5, quantity volume_ratio.
softplan: 1
world:
  bounds: {min: [-2, -2, -2], max: [2, 2, 2]}
  gravity: [0, 0, 0]
body:
  mesh: {type: icosphere, level: 1, radius: 0.3}
  position: [0, 0, 0]
  mass: 1.0
  stiffness: 1.0
  gas_amount: 20.0
simulation:
  dt: 1.0e-3
  max_time: 2.0
