# two_balls: two free soft balls collide head-on in zero gravity. The body (the robot) is thrown
# at 1 m/s at a soft obstacle of the same make resting 0.7 m away; they touch, both flatten and
# push apart. No planning: the run is free, like the drop scenes. Shows two-way soft–soft contact,
# and its momentum balance: the pair's total momentum stays that of the thrown ball.
softplan: 1

world:
  bounds: {min: [-3.0, -1.0, -1.0], max: [3.0, 1.0, 1.0]}
  gravity: [0.0, 0.0, 0.0]

body:
  mesh: {type: icosphere, level: 3, radius: 0.25}  # 642 nodes
  position: [-0.6, 0.0, 0.0]
  velocity: [1.0, 0.0, 0.0]
  mass: 0.5
  stiffness: 500.0
  damping: 0.05
  gas_amount: 5.0
  friction: 0.0

soft_obstacles:
  - name: target_ball
    mesh: {type: icosphere, level: 3, radius: 0.25}
    position: [0.6, 0.0, 0.0]
    mass: 0.5
    stiffness: 500.0
    damping: 0.05
    gas_amount: 5.0
    friction: 0.0

simulation:
  dt: auto
  max_time: 1.5

render:
  camera: {position: [0.0, 1.5, 3.5], target: [0.0, 0.0, 0.0]}
