"""The shipped soft-world scenes reach their expected outcomes on both backends: the ball pushes
through the curtain and squeezes past the blob with no node through a soft surface, the two free
balls collide and part, and fragile_shortcut takes the long way round the paper screen, leaving it
within its limits, while the same scene without the screen's limits goes straight through it."""
import re

import pytest

import softplan

BACKENDS = ["native", "bullet"]


def run_scene(scene, backend):
    result = softplan.run(scene, backend=backend)
    report = result.report
    assert report["tunnelled_nodes"] == 0, report["message"]
    return result, report


def passes_door_a(report):
    """Whether the planned path crosses the wall (x = 0) through the screen's doorway
    (|z| < 0.4) rather than the open one (z > 0.65)."""
    path = [p["position"] for p in report["path"]]
    for a, b in zip(path, path[1:]):
        if (a[0] < 0.0) != (b[0] < 0.0):
            t = a[0] / (a[0] - b[0])
            z = a[2] + t * (b[2] - a[2])
            return abs(z) < 0.4
    raise AssertionError(f"the path never crosses the wall: {path}")


@pytest.mark.parametrize("backend", BACKENDS)
def test_curtain_door_pushes_through_the_curtain(scenes, backend):
    result, report = run_scene(softplan.load_scene(scenes / "curtain_door.yaml"), backend)
    assert result.success, report["message"]
    [curtain] = report["soft_obstacles"]
    assert curtain["name"] == "curtain"
    # The curtain was pushed aside, not left hanging: its free edge moved more than the ball's
    # diameter.
    assert curtain["max_displacement"] > 0.5


@pytest.mark.parametrize("backend", BACKENDS)
def test_soft_gap_deforms_the_ball_and_the_blob(scenes, backend):
    result, report = run_scene(softplan.load_scene(scenes / "soft_gap.yaml"), backend)
    assert result.success, report["message"]
    [blob] = report["soft_obstacles"]
    # The blob is pressed down to well under its rest volume (measured 0.72 on native, 0.72 on
    # Bullet) and takes energy; the ball is squeezed too.
    assert blob["min_volume_ratio"] < 0.9
    assert blob["energy_absorbed"] > 0.1
    assert report["min_volume_ratio"] < 1.0


@pytest.mark.parametrize("backend", BACKENDS)
def test_two_balls_collide_and_part(scenes, backend):
    result, report = run_scene(softplan.load_scene(scenes / "two_balls.yaml"), backend)
    assert report["outcome"] == "completed", report["message"]
    [target] = report["soft_obstacles"]
    # The target ball was hit and moved along x (its centre started at x = 0.6).
    final = result.soft_obstacle_positions["target_ball"].mean(axis=0)
    assert final[0] > 0.8
    assert target["energy_absorbed"] > 0.0


@pytest.mark.parametrize("backend", BACKENDS)
def test_fragile_shortcut_takes_the_long_route_and_spares_the_screen(scenes, backend):
    result, report = run_scene(softplan.load_scene(scenes / "fragile_shortcut.yaml"), backend)
    assert result.success, report["message"]
    assert not passes_door_a(report)
    [screen] = report["soft_obstacles"]
    assert screen["max_spring_strain"] < 0.02
    assert report["replans"] == 0


@pytest.mark.parametrize("backend", BACKENDS)
def test_fragile_shortcut_without_limits_goes_through_the_screen(scenes, backend, tmp_path):
    text = (scenes / "fragile_shortcut.yaml").read_text()
    unlimited, removed = re.subn(r"\n    limits:\n      max_spring_strain: 0\.02\n", "\n", text)
    assert removed == 1
    path = tmp_path / "fragile_shortcut_unlimited.yaml"
    path.write_text(unlimited)
    result, report = run_scene(softplan.load_scene(path), backend)
    assert result.success, report["message"]
    assert passes_door_a(report)
    [screen] = report["soft_obstacles"]
    assert screen["max_spring_strain"] > 0.02  # it would have broken the removed limit
