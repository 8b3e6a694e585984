"""softplan.render draws the soft obstacles of a Scene (at rest) and of a Simulator (where they
are now) as the frames of `softplan run --frames` do."""
import numpy as np

import softplan

WIDTH, HEIGHT = 80, 60

SCENE = """softplan: 1
world:
  bounds: {min: [-1, -1, -1], max: [1, 1, 1]}
  gravity: [0, 0, 0]
body:
  mesh: {type: icosphere, level: 1, radius: 0.1}
  position: [-0.6, 0, 0]
%s
simulation:
  max_time: 0.1
render:
  camera: {position: [0, 0, 3], target: [0, 0, 0]}
"""

PILLOW = """soft_obstacles:
  - name: pillow
    mesh: {type: icosphere, level: 2, radius: 0.3}
    position: [0.4, 0, 0]
    mass: 0.5
    stiffness: 100
    gas_amount: 5
"""


def load(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return softplan.load_scene(path)


def differing(image, reference):
    """Pixels of the right half (where the pillow is) that differ from the reference picture."""
    right = image[:, WIDTH // 2 + 4:].astype(int)
    other = reference[:, WIDTH // 2 + 4:].astype(int)
    return int((np.abs(right - other).sum(axis=2) > 6).sum())


def test_a_scene_and_a_simulator_show_their_soft_obstacle(tmp_path):
    with_pillow = load(tmp_path, "pillow.yaml", SCENE % PILLOW)
    without = load(tmp_path, "alone.yaml", SCENE % "")
    alone = softplan.render(without, width=WIDTH, height=HEIGHT)
    at_rest = softplan.render(with_pillow, width=WIDTH, height=HEIGHT)
    # The pillow: 0.3 m at 3 m over 60 rows at 45 degrees, a disc of about 7 px radius.
    assert differing(at_rest, alone) > 80
    sim = softplan.Simulator(with_pillow)
    assert np.array_equal(softplan.render(sim, width=WIDTH, height=HEIGHT),
                          softplan.render(with_pillow, width=WIDTH, height=HEIGHT))
