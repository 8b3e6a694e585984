# jelly_slot: a jelly ball (tetrahedral FEM body: stable Neo-Hookean, E = 10 kPa, 125 nodes, 384
# tets) squeezes through a 0.44 m slot between two slabs, narrower than its 0.50 m diameter: the
# volumetric counterpart of narrow_gap.yaml. The slabs' sharp edges concentrate the strain where
# the ball enters: a pass that stretches an element past max_principal_strain breaks its segment
# and the planner replans (report.json: removed_edges, body.max_principal_strain). No gravity;
# the slabs are frictionless (a wet jelly), which lets the surface slide into the slot instead of
# being held back while the follower pulls the rest of the body on.
softplan: 1

world:
  bounds: {min: [-2.0, -1.0, -1.0], max: [2.0, 1.0, 1.0]}
  gravity: [0.0, 0.0, 0.0]

obstacles:
  # The slabs reach past the world bounds so that the slot is the only way through.
  - type: box
    name: lower_slab
    center: [0.0, -0.73, 0.0]    # top face at y = -0.22
    half_extents: [0.1, 0.51, 1.2]
  - type: box
    name: upper_slab
    center: [0.0, 0.73, 0.0]     # bottom face at y = +0.22
    half_extents: [0.1, 0.51, 1.2]

body:
  mesh: {type: tet_ball, radius: 0.25, level: 1}
  # 65 kg of jelly (density 1000 kg/m^3 over the ball's volume).
  material: {model: neo_hookean, youngs_modulus: 1.0e4, poisson_ratio: 0.4, density: 1000,
             damping: 0.01}
  friction: 0.0

task:
  start: [-1.2, 0.0, 0.0]
  goal: [1.2, 0.0, 0.0]
  goal_tolerance: 0.1

planner:
  type: prm
  clearance: 0.1   # the slot (0.44 m) admits the point robot with 0.1 m clearance

follower:
  type: hybrid
  speed: 0.5
  force: 100.0     # N, spread over the nodes by mass: the default 20 N barely moves 65 kg

simulation:
  dt: auto
  max_time: 20.0

constraints:
  max_principal_strain: 1.0     # a jelly stretches: an element may double in length
  min_element_volume_ratio: 0.2
