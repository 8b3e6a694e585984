# stiff_block: a stiff foam block (tetrahedral FEM body: corotated, E = 200 kPa; a 0.40 m cube,
# 27 nodes, 48 tets) in front of a 0.30 m slot between two slabs. Through the slot it would have
# to give 25% of its height, more than its max_principal_strain of 0.1 allows: every pass breaks
# the strain limit where the slabs' edges bite, the failed places are sealed, and the run ends
# with no_safe_path (exit 3, every removed edge `max_principal_strain`) before simulation.max_time.
# No gravity.
softplan: 1

world:
  bounds: {min: [-2.0, -1.0, -1.0], max: [2.0, 1.0, 1.0]}
  gravity: [0.0, 0.0, 0.0]

obstacles:
  # The slabs reach past the world bounds so that the slot is the only way through.
  - type: box
    name: lower_slab
    center: [0.0, -0.66, 0.0]    # top face at y = -0.15
    half_extents: [0.1, 0.51, 1.2]
  - type: box
    name: upper_slab
    center: [0.0, 0.66, 0.0]     # bottom face at y = +0.15
    half_extents: [0.1, 0.51, 1.2]

body:
  mesh: {type: tet_box, size: [0.4, 0.4, 0.4], resolution: 2}
  # 64 kg (density 1000 kg/m^3 over the cube's volume).
  material: {model: corotated, youngs_modulus: 2.0e5, poisson_ratio: 0.3, density: 1000,
             damping: 0.01}
  friction: 0.0

task:
  start: [-0.7, 0.0, 0.0]
  goal: [0.7, 0.0, 0.0]
  goal_tolerance: 0.1

planner:
  type: prm
  clearance: 0.1   # the slot (0.30 m) admits the point robot with 0.1 m clearance

follower:
  type: hybrid
  speed: 0.5
  force: 500.0     # N: enough to press the block into the slot, so the strain limit decides

simulation:
  dt: auto
  max_time: 60.0

constraints:
  max_principal_strain: 0.1
  min_element_volume_ratio: 0.5
