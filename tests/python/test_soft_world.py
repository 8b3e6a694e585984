"""A soft world from Python: each soft obstacle's name and node positions on a Simulator and at
the end of a run (RunResult.soft_obstacle_positions), and report.json's soft_obstacles through
RunResult.soft_obstacles, in a rigid world and in a soft one."""
import numpy as np
import pytest

import softplan

# An anchored soft pillow on the floor under the drop scene's ball (1 m below it).
PILLOW = """
soft_obstacles:
  - name: pillow
    mesh: {type: icosphere, level: 2, radius: 0.3}
    position: [0.0, 0.3, 0.0]
    mass: 0.5
    stiffness: 200.0
    damping: 0.05
    gas_amount: 5.0
    anchors:
      - {min: [-0.5, -0.1, -0.5], max: [0.5, 0.05, 0.5]}
"""


def test_a_rigid_world_has_no_soft_obstacles(scenes):
    scene = softplan.load_scene(scenes / "drop_low_pressure.yaml")
    sim = softplan.Simulator(scene)
    assert sim.soft_obstacle_names == []
    with pytest.raises(IndexError):
        sim.soft_obstacle_positions(0)
    with pytest.raises(KeyError):
        sim.soft_obstacle_positions("pillow")
    with pytest.raises(TypeError):
        sim.soft_obstacle_positions(1.5)
    result = softplan.run(scene.with_overrides({"simulation.max_time": 0.05}))
    assert result.soft_obstacles == []
    assert result.report["soft_obstacles"] == []
    assert result.soft_obstacle_positions == {}


@pytest.fixture
def pillow_scene(scenes, tmp_path):
    text = (scenes / "drop_low_pressure.yaml").read_text() + PILLOW
    path = tmp_path / "drop_on_pillow.yaml"
    path.write_text(text)
    return softplan.load_scene(path)


def test_a_simulator_shows_each_soft_obstacle(pillow_scene):
    sim = softplan.Simulator(pillow_scene)
    assert sim.soft_obstacle_names == ["pillow"]
    x0 = sim.soft_obstacle_positions(0)
    assert x0.shape == (162, 3) and x0.dtype == np.float64
    assert np.array_equal(sim.soft_obstacle_positions("pillow"), x0)
    assert np.array_equal(sim.soft_obstacle_positions(-1), x0)
    assert sim.soft_obstacle_faces(0).shape == (320, 3)
    assert np.allclose(x0.mean(axis=0), [0.0, 0.3, 0.0], atol=1e-9)
    x0[0] = 99.0  # a copy
    assert sim.soft_obstacle_positions(0)[0, 0] != 99.0
    snapshot = sim.snapshot()
    before = sim.soft_obstacle_positions(0)
    sim.step(200)
    assert not np.array_equal(sim.soft_obstacle_positions(0), before)  # it sags under gravity
    sim.restore(snapshot)
    assert np.array_equal(sim.soft_obstacle_positions(0), before)  # the world rewinds too


def test_a_run_reports_each_soft_obstacle(pillow_scene):
    result = softplan.run(pillow_scene.with_overrides({"simulation.max_time": 1.5}))
    assert [o["name"] for o in result.soft_obstacles] == ["pillow"]
    pillow = result.soft_obstacles[0]
    assert pillow["max_displacement"] > 0.0  # the ball landed on it
    assert pillow["energy_absorbed"] > 0.0
    assert 0.0 < pillow["min_volume_ratio"] <= 1.0
    end = result.soft_obstacle_positions["pillow"]
    assert end.shape == (162, 3)
