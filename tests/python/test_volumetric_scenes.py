"""The shipped volumetric-body scenes reach their expected outcomes on both backends: the jelly
ball squeezes through the slot narrower than its diameter, the stiff block is refused by its
strain limit (no_safe_path, every removed edge `max_principal_strain`, not a time-out), and the
ball read from a Gmsh file reaches its goal. Each report names the body volumetric, with its
element count and the worst element's strain and volume ratio and where they were."""
import pytest

import softplan

BACKENDS = ["native", "bullet"]


def run_scene(scenes, name, backend):
    result = softplan.run(softplan.load_scene(scenes / name), backend=backend)
    report = result.report
    assert report["tunnelled_nodes"] == 0, report["message"]
    body = report["body"]
    assert body["kind"] == "volumetric"
    assert body["elements"] > 0
    worst = body["max_principal_strain"]
    assert 0 <= worst["where"]["element"] < body["elements"]
    assert 0.0 <= worst["where"]["time"] <= report["simulated_seconds"] + 1e-9
    smallest = body["min_element_volume_ratio"]
    assert 0 <= smallest["where"]["element"] < body["elements"]
    return result, report


@pytest.mark.parametrize("backend", BACKENDS)
def test_jelly_slot_squeezes_through(scenes, backend):
    result, report = run_scene(scenes, "jelly_slot.yaml", backend)
    assert result.success, report["message"]
    assert report["final_centroid"][0] > 1.0  # past the slabs (x = 0.1), at the goal (x = 1.2)
    # Through a 0.44 m slot the 0.50 m ball is squeezed: its worst element is strained by far
    # more than the 12% the slot takes off its diameter (measured 1.06 on native, 0.60 on Bullet).
    assert report["body"]["max_principal_strain"]["value"] > 0.12
    assert report["body"]["min_element_volume_ratio"]["value"] < 0.9


@pytest.mark.parametrize("backend", BACKENDS)
def test_stiff_block_is_refused_by_its_strain_limit(scenes, backend):
    result, report = run_scene(scenes, "stiff_block.yaml", backend)
    assert report["outcome"] == "no_safe_path", report["message"]
    assert report["exit_code"] == 3
    removed = report["removed_edges"]
    assert removed, "no segment failed"
    assert {e["constraint"] for e in removed} == {"max_principal_strain"}
    for edge in removed:
        assert edge["limit"] == pytest.approx(0.1)
        assert edge["value"] > edge["limit"]
    by_constraint = report["failure"]["failures_by_constraint"]
    assert by_constraint["max_principal_strain"] == len(removed)
    assert report["simulated_seconds"] < 60.0  # simulation.max_time: not a time-out


@pytest.mark.parametrize("backend", BACKENDS)
def test_gmsh_jelly_reaches_its_goal(scenes, backend):
    result, report = run_scene(scenes, "gmsh_jelly.yaml", backend)
    assert result.success, report["message"]
    assert report["nodes"] == 470  # scenes/meshes/gmsh_ball.msh
    assert report["body"]["elements"] == 1812


def test_run_result_body_is_the_reports(scenes):
    result = softplan.run(softplan.load_scene(scenes / "jelly_slot.yaml"))
    assert result.body == result.report["body"]
    assert result.body["kind"] == "volumetric"
    pressure = softplan.run(softplan.load_scene(scenes / "drop_low_pressure.yaml"))
    assert pressure.body == {"kind": "pressure", "elements": 0}


def test_settings_show_the_material(scenes):
    scene = softplan.load_scene(scenes / "stiff_block.yaml")
    assert scene.settings["body"]["material"] == {
        "model": "corotated", "youngs_modulus": 2.0e5, "poisson_ratio": 0.3, "density": 1000.0,
        "damping": 0.01}
    assert scene.limits["max_principal_strain"] == 0.1
    assert scene.limits["min_element_volume_ratio"] == 0.5
    assert "material" not in softplan.load_scene(scenes / "narrow_gap.yaml").settings["body"]
