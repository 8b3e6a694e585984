# curtain_door: a wall spans the world with one doorway, 0.8 m wide and 0.8 m high, closed by a
# cloth curtain hung from the lintel (a 16×16 sheet, its top row of nodes anchored). The ball
# (0.5 m across) must push through it to reach the goal: the curtain is soft, so the planner routes
# through it at a small deformation cost, and the follower pushes the cloth aside. No gravity: the
# anchors alone hold the curtain.
softplan: 1

world:
  bounds: {min: [-2.0, -1.0, -1.0], max: [2.0, 1.0, 1.0]}
  gravity: [0.0, 0.0, 0.0]

obstacles:
  # Wall at x = 0 (0.2 m thick) with the doorway |y| < 0.4, |z| < 0.4.
  - {type: box, name: lintel, center: [0.0, 0.72, 0.0], half_extents: [0.1, 0.32, 1.2]}
  - {type: box, name: sill, center: [0.0, -0.72, 0.0], half_extents: [0.1, 0.32, 1.2]}
  - {type: box, name: left_jamb, center: [0.0, 0.0, -0.8], half_extents: [0.1, 0.4, 0.4]}
  - {type: box, name: right_jamb, center: [0.0, 0.0, 0.8], half_extents: [0.1, 0.4, 0.4]}

body:
  mesh: {type: icosphere, level: 3, radius: 0.25}
  mass: 0.5
  stiffness: 500.0
  damping: 0.05
  gas_amount: 5.0

soft_obstacles:
  - name: curtain
    # The sheet lies in its local x–y plane; turned 90° about y its normal points along x, the
    # way through the door. It hangs 0.15 m in front of the wall, its top edge behind the lintel.
    mesh: {type: sheet, size: [0.9, 0.9], resolution: 16}
    rotation_deg: [0.0, 90.0, 0.0]
    position: [-0.25, 0.0, 0.0]
    gas_amount: 0.0
    mass: 0.05
    stiffness: 50.0
    damping: 0.02
    friction: 0.2
    anchors:
      - {min: [-0.3, 0.44, -0.5], max: [-0.2, 0.46, 0.5]}  # the top row of nodes

task:
  start: [-1.2, 0.0, 0.0]
  goal: [1.2, 0.0, 0.0]
  goal_tolerance: 0.1

planner:
  type: prm
  clearance: 0.1

follower:
  type: hybrid
  speed: 0.5

simulation:
  dt: auto
  max_time: 20.0

constraints:
  max_spring_strain: 0.5
  min_volume_ratio: 0.5
