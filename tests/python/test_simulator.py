"""softplan.Simulator: stepping, arrays, forces, snapshots, both backends."""
import numpy as np
import pytest

import softplan


@pytest.fixture
def drop(scenes):
    return softplan.load_scene(scenes / "drop_low_pressure.yaml")


@pytest.mark.parametrize("backend", ["native", "bullet"])
def test_free_fall_then_landing(drop, backend):
    sim = softplan.Simulator(drop, backend=backend)
    assert sim.backend == backend
    x0 = sim.positions
    assert x0.shape == (sim.node_count, 3) and x0.dtype == np.float64
    assert sim.step(100) == 100
    assert sim.step_count == 100
    assert drop.dt == "auto" and 0.0 < sim.dt < 3e-3  # resolved from the body
    assert sim.time == pytest.approx(100 * sim.dt)
    # Falling: every node moved down, velocities point down.
    assert np.all(sim.positions[:, 1] < x0[:, 1])
    assert np.all(sim.velocities[:, 1] < 0)
    assert sim.status["ok"]
    assert 0.5 < sim.material["volume_ratio"] < 1.5


def test_positions_are_a_copy(drop):
    sim = softplan.Simulator(drop)
    a = sim.positions
    sim.step(5)
    assert not np.array_equal(a, sim.positions)


def test_external_forces_move_the_body(drop):
    sim = softplan.Simulator(drop.with_overrides({"world.gravity": [0, 0, 0]}))
    push = np.zeros((sim.node_count, 3))
    push[:, 0] = 1.0
    sim.set_external_forces(push)
    sim.step(1)
    assert sim.centroid[0] > 0.0
    with pytest.raises(ValueError):
        sim.set_external_forces(np.zeros((3, 3)))
    with pytest.raises(ValueError):
        sim.set_external_forces(np.full((sim.node_count, 3), np.nan))


@pytest.mark.parametrize("backend", ["native", "bullet"])
def test_snapshot_restore_is_bit_exact(drop, backend):
    sim = softplan.Simulator(drop, backend=backend)
    sim.step(20)
    snap = sim.snapshot()
    assert snap.backend == backend and snap.step_count == 20
    sim.step(30)
    after = sim.positions
    sim.restore(snap)
    assert sim.step_count == 20
    sim.step(30)
    assert np.array_equal(sim.positions, after)


def test_foreign_snapshot_is_refused(drop, scenes):
    native = softplan.Simulator(drop, backend="native")
    bullet = softplan.Simulator(drop, backend="bullet")
    with pytest.raises(ValueError, match="backend"):
        native.restore(bullet.snapshot())
    other = softplan.Simulator(softplan.load_scene(scenes / "narrow_gap.yaml"))
    with pytest.raises(ValueError, match="model"):
        native.restore(other.snapshot())


def test_unstable_step_stops_and_says_where(drop):
    sim = softplan.Simulator(drop.with_overrides({"simulation.dt": 0.05, "body.stiffness": 5000}))
    taken = sim.step(1000)
    assert taken < 1000
    status = sim.status
    assert not status["ok"] and status["quantity"] and status["step"] == taken + 1


def test_stats_and_stage_times(drop):
    sim = softplan.Simulator(drop)
    sim.step(3)
    stats = sim.stats
    assert stats["volume_ratio"] > 0
    assert "springs" in stats["stage_seconds"]


def test_bad_arguments(drop):
    sim = softplan.Simulator(drop)
    with pytest.raises(ValueError):
        sim.step(-1)
    with pytest.raises(ValueError):
        sim.step(1, dt=0.0)
    with pytest.raises(softplan.SceneError, match="unknown backend"):
        softplan.Simulator(drop, backend="physx")
