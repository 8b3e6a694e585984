"""softplan.run: the same run as `softplan run`, results in memory, callbacks."""
import json
import subprocess

import numpy as np
import pytest

import softplan


def cli_run(cli, scene_path, out, *args):
    done = subprocess.run([cli, "run", str(scene_path), "--out", str(out), *args],
                          capture_output=True, text=True, check=False)
    report = json.loads((out / "report.json").read_text())
    trajectory = np.loadtxt(out / "trajectory.csv", delimiter=",", skiprows=1, ndmin=2)
    return done.returncode, report, trajectory


def without_timings(report):
    report = dict(report)
    for key in ("wall_seconds", "scene"):
        report.pop(key, None)
    if "roadmap" in report:
        report["roadmap"] = {k: v for k, v in report["roadmap"].items() if k != "plan_seconds"}
    return report


def test_narrow_gap_matches_the_cli_bit_for_bit(scenes, cli, tmp_path):
    path = scenes / "narrow_gap.yaml"
    result = softplan.run(softplan.load_scene(path))
    code, report, rows = cli_run(cli, path, tmp_path)
    assert code == result.exit_code == 0
    assert result.success and result.outcome == "success"
    t = result.trajectory
    mine = np.column_stack([t["time"], t["centroid"], t["volume_ratio"], t["max_strain"],
                            t["contacts"], t["kinetic_energy"], t["tunnelled_nodes"],
                            t["segment_from"], t["segment_to"], t["returning"]])
    assert mine.shape == rows.shape
    assert np.array_equal(mine, rows)  # exact: the CSV holds round-trip decimal text
    assert without_timings(result.report) == without_timings(report)


def test_roadmap_is_readable(scenes):
    result = softplan.run(softplan.load_scene(scenes / "narrow_gap.yaml"))
    roadmap = result.roadmap
    milestones, edges = roadmap["milestones"], roadmap["edges"]
    assert milestones.shape == (result.report["roadmap"]["milestones"], 3)
    assert edges.shape == (result.report["roadmap"]["edges"], 2)
    assert edges.max() < len(milestones)
    path = roadmap["path"]
    assert [p["milestone"] for p in result.report["path"]] == list(path)
    assert np.array_equal(milestones[path], roadmap["path_positions"])


def test_free_run_and_overrides(scenes):
    scene = softplan.load_scene(scenes / "drop_low_pressure.yaml").with_overrides(
        {"simulation.max_time": 0.2})
    result = softplan.run(scene, backend="bullet")
    assert result.outcome == "completed" and result.roadmap is None
    assert result.report["backend"] == "bullet"
    assert len(result.trajectory["time"]) == result.report["steps"] + 1


def test_a_body_through_an_obstacle_is_tunnelled_not_completed(scenes):
    path = scenes.parent / "tests" / "reliability" / "cases" / "tunnel_through_slab.yaml"
    seen = []
    result = softplan.run(softplan.load_scene(path), on_step=seen.append)
    assert result.outcome == "tunnelled" and result.exit_code == 8 and not result.success
    assert result.report["tunnelled_nodes"] == 162
    per_step = result.trajectory["tunnelled_nodes"]
    assert per_step.sum() >= 162 and per_step[0] == 0
    assert [r["tunnelled_nodes"] for r in seen] == list(per_step)
    # With the backend's swept contacts the same throw stops at the slab.
    swept = softplan.run(softplan.load_scene(path).with_overrides(
        {"simulation.continuous_contacts": True}))
    assert swept.outcome == "completed" and swept.report["tunnelled_nodes"] == 0


def test_callback_sees_every_record_in_order(scenes):
    scene = softplan.load_scene(scenes / "drop_low_pressure.yaml").with_overrides(
        {"simulation.max_time": 0.1})
    seen = []
    result = softplan.run(scene, on_step=seen.append)
    assert [r["index"] for r in seen] == list(range(result.report["steps"] + 1))
    assert seen[-1]["time"] == result.report["simulated_seconds"]


def test_callback_error_is_raised_after_the_run(scenes):
    scene = softplan.load_scene(scenes / "drop_low_pressure.yaml").with_overrides(
        {"simulation.max_time": 0.1})
    calls = []

    def fail(record):
        calls.append(record)
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        softplan.run(scene, on_step=fail)
    assert len(calls) == 1


def test_seeds_and_planners(scenes):
    scene = softplan.load_scene(scenes / "narrow_gap.yaml").with_overrides(
        {"body.mesh": {"type": "icosphere", "level": 2, "radius": 0.25}})
    a = softplan.run(scene, seed=3, planner="lazy_prm")
    b = softplan.run(scene, seed=3, planner="lazy_prm")
    assert a.report["planner"] == "lazy_prm" and a.report["seed"] == 3
    assert np.array_equal(a.trajectory["centroid"], b.trajectory["centroid"])
    with pytest.raises(ValueError, match="unknown planner"):
        softplan.run(scene, planner="rrt_star")


def test_callback_error_stops_a_long_run_at_its_next_step(scenes):
    # 10 000 s of simulated time would take minutes: the run must end right after the error.
    scene = softplan.load_scene(scenes / "drop_low_pressure.yaml").with_overrides(
        {"simulation.max_time": 10000.0})

    def stop(record):
        if record["index"] == 5:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        softplan.run(scene, on_step=stop)


def test_wall_clock_budget_and_failure_taxonomy(scenes):
    scene = softplan.load_scene(scenes / "narrow_gap.yaml")
    result = softplan.run(scene, max_wall_seconds=0.001)
    assert result.outcome == "time_budget" and result.exit_code == 6
    assert result.report["failure"]["budget"] == "simulation.max_wall_seconds"
    with pytest.raises(ValueError, match="max_wall_seconds"):
        softplan.run(scene, max_wall_seconds=-1.0)


def test_roadmap_cache_reuses_the_initial_roadmap(scenes, tmp_path):
    scene = softplan.load_scene(scenes / "narrow_gap.yaml").with_overrides(
        {"body.mesh": {"type": "icosphere", "level": 2, "radius": 0.25}})
    first = softplan.run(scene, roadmap_cache=str(tmp_path))
    second = softplan.run(scene, roadmap_cache=str(tmp_path))
    assert first.report["planner_trace"]["cache"] == "miss"
    assert second.report["planner_trace"]["cache"] == "hit"
    assert np.array_equal(first.trajectory["centroid"], second.trajectory["centroid"])


def test_dt_auto_and_the_implicit_solver_are_reported(scenes):
    scene = softplan.load_scene(scenes / "drop_low_pressure.yaml").with_overrides(
        {"simulation.max_time": 0.5})
    explicit = softplan.run(scene).report
    assert explicit["dt_auto"] and explicit["solver"] is None
    assert explicit["dt"] == pytest.approx(0.7 * explicit["stable_dt"])
    implicit = softplan.run(scene.with_overrides(
        {"simulation.integrator": "implicit_euler", "simulation.dt": 0.01})).report
    assert not implicit["dt_auto"] and implicit["stable_dt"] is None
    solver = implicit["solver"]
    assert solver["newton_iterations_max"] >= 1
    assert solver["max_residual"] <= 1e-5  # every step converged (an unconverged one is retried)
    assert solver["linear_iterations_total"] >= solver["newton_iterations_max"]


def test_step_stats_carry_the_solver_figures(scenes):
    scene = softplan.load_scene(scenes / "drop_low_pressure.yaml").with_overrides(
        {"simulation.integrator": "implicit_euler", "simulation.dt": 0.02})
    sim = softplan.Simulator(scene)
    assert sim.dt == 0.02
    sim.step(3)
    stats = sim.stats
    for key in ("newton_iterations", "solver_iterations", "solver_residual", "linear_residual",
                "substeps", "retries"):
        assert key in stats
    assert stats["solver_residual"] <= 1e-5
