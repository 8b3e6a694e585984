# drop_high_pressure: a soft ball with much gas (nRT = 60 J) dropped from 1 m onto a floor.
# Demonstrates the pressure model: the inflated ball rests visibly larger and keeps its shape on
# landing. Gravity-free uniform-scaling estimate s(s-1) = 3nRT/(k sum L0^2), sum L0^2 = 10.95 m^2
# for this mesh: s = 1.144 here against 1.014 for drop_low_pressure.yaml (identical but for
# gas_amount). No task: this scene is simulated, not planned.
softplan: 1

world:
  bounds: {min: [-2.0, -0.5, -2.0], max: [2.0, 3.0, 2.0]}
  gravity: [0.0, -9.81, 0.0]

obstacles:
  - type: plane
    name: floor
    normal: [0, 1, 0]
    offset: 0.0
    friction: 0.5

body:
  mesh: {type: icosphere, level: 3, radius: 0.5}  # 642 nodes
  position: [0.0, 1.5, 0.0]  # lowest point 1.0 m above the floor
  mass: 1.0
  stiffness: 100.0
  damping: 0.05
  gas_amount: 60.0
  friction: 0.5
  restitution: 0.0

simulation:
  # auto: 0.7 of the stable step estimated from the body (2.77e-3 s, springs, gas and damping
  # included), i.e. 1.94e-3 s; bisection finds it stable up to 2.8e-3 s
  # (tests/sim/stable_step_test.cpp; docs/simulator.md, "dt: auto").
  dt: auto
  max_time: 3.0

render:
  camera: {position: [3.0, 2.0, 4.0], target: [0.0, 0.6, 0.0]}
