# soft_gap: a wall with a window 0.5 m high and 0.6 m wide, the lower half of which is filled by a
# soft blob anchored to the sill (a pressurised ellipsoid, its bottom nodes pinned). The ball is
# 0.5 m across: it fits the window's free half only by flattening, and pushes the blob down as it
# goes, so both bodies deform. No gravity.
softplan: 1

world:
  bounds: {min: [-2.0, -1.0, -1.0], max: [2.0, 1.0, 1.0]}
  gravity: [0.0, 0.0, 0.0]

obstacles:
  # Wall at x = 0 (0.2 m thick); the window is |y| < 0.25, |z| < 0.3.
  - {type: box, name: sill, center: [0.0, -0.76, 0.0], half_extents: [0.1, 0.51, 1.2]}
  - {type: box, name: lintel, center: [0.0, 0.76, 0.0], half_extents: [0.1, 0.51, 1.2]}
  - {type: box, name: left_wall, center: [0.0, 0.0, -0.75], half_extents: [0.1, 0.25, 0.45]}
  - {type: box, name: right_wall, center: [0.0, 0.0, 0.75], half_extents: [0.1, 0.25, 0.45]}

body:
  mesh: {type: icosphere, level: 3, radius: 0.25}
  mass: 0.5
  stiffness: 500.0
  damping: 0.05
  gas_amount: 5.0

soft_obstacles:
  - name: blob
    # Fills y in [-0.25, 0] across the window (z in [-0.29, 0.29]); its bottom rows are pinned to
    # the sill's top face (y = -0.25).
    mesh: {type: ellipsoid, level: 3, radii: [0.1, 0.125, 0.29]}
    position: [0.0, -0.125, 0.0]
    mass: 0.5
    stiffness: 300.0
    damping: 0.05
    gas_amount: 1.0
    friction: 0.2
    anchors:
      - {min: [-0.2, -0.26, -0.4], max: [0.2, -0.23, 0.4]}

task:
  start: [-1.2, 0.1, 0.0]
  goal: [1.2, 0.1, 0.0]
  goal_tolerance: 0.1

planner:
  type: prm
  clearance: 0.1

follower:
  type: hybrid
  speed: 0.3

simulation:
  dt: auto
  max_time: 20.0

constraints:
  max_spring_strain: 0.5
  min_volume_ratio: 0.5
