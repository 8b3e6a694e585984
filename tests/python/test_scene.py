"""softplan.load_scene, Scene, overrides and SceneError."""
import pytest

import softplan


def test_load_reads_the_settings(scenes):
    scene = softplan.load_scene(scenes / "narrow_gap.yaml")
    assert scene.name == "narrow_gap"
    assert scene.has_task
    assert scene.task["start"] == (-1.2, 0.0, 0.0)
    assert scene.task["goal"] == (1.2, 0.0, 0.0)
    assert scene.backend == "native"
    assert scene.planner == "prm"
    assert scene.body_nodes == 642
    assert [o["type"] for o in scene.obstacles] == ["box", "box"]
    assert scene.limits == {"max_spring_strain": 0.5, "min_volume_ratio": 0.5,
                            "max_principal_strain": 0.5, "min_element_volume_ratio": 0.2}


def test_soft_obstacles_are_listed_like_the_obstacles(tmp_path):
    path = tmp_path / "soft.yaml"
    path.write_text(
        "softplan: 1\n"
        "body: {mesh: {level: 2, radius: 0.25}}\n"
        "planner: {soft_cost: 2}\n"
        "soft_obstacles:\n"
        "  - {name: blob, position: [2, 0, 0], mesh: {level: 1, radius: 0.3}}\n"
        "  - {name: curtain, position: [-2, 0, 0], mesh: {type: sheet, resolution: 3}}\n")
    scene = softplan.load_scene(path)
    assert [o["name"] for o in scene.soft_obstacles] == ["blob", "curtain"]
    assert [o["type"] for o in scene.soft_obstacles] == ["icosphere", "sheet"]
    assert [o["nodes"] for o in scene.soft_obstacles] == [42, 16]
    assert scene.soft_obstacles[1]["position"] == (-2.0, 0.0, 0.0)
    assert scene.settings["planner"]["soft_cost"] == 2.0
    assert scene.settings["planner"]["soft_obstacles"] == "cost"
    assert softplan.load_scene(path.parent / "soft.yaml").soft_obstacles == scene.soft_obstacles
    assert scene.obstacles == []


def test_mesh_obstacles_say_what_they_turned_out_to_be(scenes):
    # plate_hole.dae is a double-sided soup: one sheet, one side of each pair kept.
    (plate,) = softplan.load_scene(scenes / "plate_hole.yaml").obstacles
    assert plate["type"] == "mesh" and plate["sides"] == "auto"
    assert (plate["solids"], plate["sheets"]) == (0, 1)
    assert plate["triangles"] == 88
    assert "kept one side of 88 double-sided face pairs" in plate["repairs"]
    (trap,) = softplan.load_scene(scenes / "bug_trap.yaml").obstacles
    assert (trap["solids"], trap["sheets"]) == (1, 0)


def test_settings_mirror_the_file_keys_with_defaults(scenes):
    scene = softplan.load_scene(scenes / "narrow_gap.yaml")
    s = scene.settings
    assert s["planner"]["type"] == scene.planner
    assert s["simulation"]["dt"] == scene.dt
    assert s["body"]["stiffness"] == scene.body_stiffness
    assert s["constraints"] == scene.limits
    assert s["follower"]["stall_time"] == 3.0  # a default the file does not set
    changed = scene.with_overrides({"follower.stall_time": 1.5}).settings
    assert changed["follower"]["stall_time"] == 1.5


def test_free_scene_has_no_task(scenes):
    scene = softplan.load_scene(scenes / "drop_low_pressure.yaml")
    assert not scene.has_task
    assert scene.task == {}


def test_overrides_give_a_new_validated_scene(scenes):
    scene = softplan.load_scene(scenes / "narrow_gap.yaml")
    stiffer = scene.with_overrides({"body.stiffness": 2500, "planner.type": "lazy_prm",
                                    "task.goal": [1.0, 0.0, 0.0]})
    assert stiffer.body_stiffness == 2500
    assert stiffer.planner == "lazy_prm"
    assert stiffer.task["goal"] == (1.0, 0.0, 0.0)
    assert scene.body_stiffness != 2500  # the original is unchanged
    assert ("body.stiffness", "2500") in stiffer.overrides


@pytest.mark.parametrize("key, value, fragment", [
    ("body.stiffness", -5, "expected a number >= 0"),
    ("planner.type", "rrt_star", "planner.type"),
    ("simulation.dt", "fast", "simulation.dt"),
    ("body.no_such_key", 1, "no_such_key"),
    ("obstacles.7.friction", 0.1, "not an index"),
    ("simulation.backend", "physx", "unknown backend `physx`"),
])
def test_bad_override_raises_a_located_scene_error(scenes, key, value, fragment):
    scene = softplan.load_scene(scenes / "narrow_gap.yaml")
    with pytest.raises(softplan.SceneError) as info:
        scene.with_overrides({key: value})
    assert any(fragment in d for d in info.value.diagnostics), info.value.diagnostics
    assert isinstance(info.value, ValueError)


def test_bad_file_raises_with_file_line_and_column(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("softplan: 1\nbody:\n  stiffness: -1\n")
    with pytest.raises(softplan.SceneError) as info:
        softplan.load_scene(bad)
    assert any(d.startswith(f"{bad}:3:") for d in info.value.diagnostics), info.value.diagnostics


def test_missing_file_raises(tmp_path):
    with pytest.raises(softplan.SceneError) as info:
        softplan.load_scene(tmp_path / "absent.yaml")
    assert "cannot open scene file" in str(info.value)


# settings is written by hand from the Scene struct (scene_bindings.cpp). Two checks keep it the
# scene file's: every key and value it gives is one the loader takes back unchanged, and the
# loader's own key lists (its "allowed keys" message) hold no key that settings neither gives nor
# names below as left out on purpose.
NOT_IN_SETTINGS = {
    "": {"softplan", "obstacles", "bullet", "soft_obstacles"},
    # material: a volumetric body's only (settings has it for one: test_volumetric_scenes.py).
    "body": {"mesh", "material"},
    "task": {"goal_region", "goal_orientation"},
    "planner": {"kinodynamic", "moving_obstacles", "wait_time", "sampler", "sampler_std_dev",
                "max_seconds", "edge_attempts", "passage_attempts", "rrt_range",
                "rrt_max_iterations", "growth_step"},
    "simulation": {"max_wall_seconds"},
    "render": {"camera"},
}


def _as_overrides(settings):
    pairs = {}
    for section, value in settings.items():
        if isinstance(value, dict):
            pairs.update({f"{section}.{key}": v for key, v in value.items()})
        else:
            pairs[section] = value
    return pairs


def _allowed_keys(scene, section):
    key = (section + "." if section else "") + "q" * 20
    with pytest.raises(softplan.SceneError) as info:
        scene.with_overrides({key: 1})
    for d in info.value.diagnostics:
        if "allowed keys: " in d:
            # An empty name is no key a file can give (the list may end in a spare slot).
            return set(d.split("allowed keys: ", 1)[1].split(", ")) - {""}
    pytest.fail(f"no allowed keys for `{section}`: {info.value.diagnostics}")


@pytest.mark.parametrize("name", ["narrow_gap.yaml", "drop_low_pressure.yaml"])
def test_settings_are_keys_and_values_the_loader_takes_back(scenes, name):
    scene = softplan.load_scene(scenes / name)
    overrides = _as_overrides(scene.settings)
    if scene.has_task:
        # With a task the body starts at task.start, which settings repeats as body.position;
        # the file may give only one of the two.
        assert overrides.pop("body.position") == scene.task["start"]
    again = scene.with_overrides(overrides)
    assert again.settings == scene.settings


def test_settings_cover_the_loaders_keys(scenes):
    scene = softplan.load_scene(scenes / "narrow_gap.yaml")
    settings = scene.settings
    sections = [""] + [k for k, v in settings.items() if isinstance(v, dict)]
    for section in sections:
        given = set(settings) if section == "" else set(settings[section])
        allowed = _allowed_keys(scene, section)
        assert given <= allowed, (section, given - allowed)
        assert allowed - given == NOT_IN_SETTINGS.get(section, set()), section
