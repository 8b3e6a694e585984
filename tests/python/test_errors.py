"""The exceptions of the Python API: FileNotFoundError, TypeError, ValueError, SceneError."""
import errno
import inspect
import pathlib
import pickle

import numpy as np
import pytest

import softplan


def test_a_missing_scene_file_is_a_file_not_found_error_with_its_path(tmp_path):
    missing = tmp_path / "nope.yaml"
    with pytest.raises(FileNotFoundError) as caught:
        softplan.load_scene(missing)
    e = caught.value
    assert isinstance(e, softplan.SceneFileNotFoundError)
    assert isinstance(e, softplan.SceneError) and isinstance(e, ValueError)
    assert e.filename == str(missing) and e.errno == errno.ENOENT
    assert e.diagnostics == [f"{missing}: error: cannot open scene file (missing or unreadable)"]
    assert str(e) == e.diagnostics[0]


def test_a_missing_mesh_file_is_a_file_not_found_error_with_the_mesh_path(tmp_path):
    scene = tmp_path / "scene.yaml"
    scene.write_text(
        "softplan: 1\n"
        "obstacles:\n"
        "  - {type: mesh, path: meshes/gone.obj}\n")
    with pytest.raises(softplan.SceneFileNotFoundError) as caught:
        softplan.load_scene(scene)
    e = caught.value
    assert e.filename == str(tmp_path / "meshes" / "gone.obj")
    (message,) = e.diagnostics
    assert message.startswith(f"{scene}:3:") and "obstacles[0].path" in message
    assert "cannot open mesh file" in message


def test_a_folder_instead_of_a_file_is_an_is_a_directory_error(tmp_path):
    with pytest.raises(IsADirectoryError) as caught:
        softplan.load_scene(tmp_path)
    e = caught.value
    assert isinstance(e, softplan.SceneIsADirectoryError) and isinstance(e, ValueError)
    assert e.filename == str(tmp_path) and e.errno == errno.EISDIR
    assert e.diagnostics == [f"{tmp_path}: error: is a directory, not a regular file"]
    # A mesh path naming a folder: the error is the folder's.
    (tmp_path / "meshes").mkdir()
    scene = tmp_path / "scene.yaml"
    scene.write_text("softplan: 1\nobstacles:\n  - {type: mesh, path: meshes}\n")
    with pytest.raises(softplan.SceneIsADirectoryError) as caught:
        softplan.load_scene(scene)
    assert caught.value.filename == str(tmp_path / "meshes")


def test_bad_yaml_is_a_located_scene_error_not_a_file_error(tmp_path):
    scene = tmp_path / "bad.yaml"
    scene.write_text("softplan: 1\nbody: {stiffness: [1, 2\n")
    with pytest.raises(softplan.SceneError) as caught:
        softplan.load_scene(scene)
    e = caught.value
    assert not isinstance(e, OSError)
    assert e.diagnostics and all(d.startswith(f"{scene}:") for d in e.diagnostics)
    assert ": error: " in e.diagnostics[0]


def test_a_bad_override_value_is_a_value_error_located_at_the_override(scenes):
    scene = softplan.load_scene(scenes / "narrow_gap.yaml")
    with pytest.raises(ValueError) as caught:
        scene.with_overrides({"body.stiffness": -5})
    assert isinstance(caught.value, softplan.SceneError)
    assert caught.value.diagnostics == [
        "<override body.stiffness>: error: body.stiffness: expected a number >= 0, got -5"]


def test_scene_errors_survive_pickling_as_a_worker_sends_them_back(tmp_path):
    for path in (tmp_path / "nope.yaml", tmp_path):
        with pytest.raises(softplan.SceneError) as caught:
            softplan.load_scene(path)
        back = pickle.loads(pickle.dumps(caught.value))
        assert type(back) is type(caught.value)
        assert back.diagnostics == caught.value.diagnostics and str(back) == str(caught.value)
        assert back.filename == caught.value.filename and back.errno == caught.value.errno


@pytest.mark.parametrize("call, fragment", [
    (lambda s: softplan.load_scene(3), "path must be a str or os.PathLike, not int"),
    (lambda s: softplan.load_scene(None), "path must be"),
    (lambda s: s.with_overrides([("body.stiffness", 5)]), "overrides must be a mapping"),
    (lambda s: s.with_overrides({1: 5}), "override key must be a str"),
    (lambda s: s.with_overrides({"body.stiffness": object()}), "not JSON serializable"),
    (lambda s: softplan.run("scenes/narrow_gap.yaml"), "scene must be a softplan.Scene"),
    (lambda s: softplan.run(s, seed="3"), "seed must be an int or None, not str"),
    (lambda s: softplan.run(s, seed=3.0), "seed must be an int or None, not float"),
    (lambda s: softplan.run(s, seed=True), "seed must be an int or None, not bool"),
    (lambda s: softplan.run(s, backend=0), "backend must be a str or None, not int"),
    (lambda s: softplan.run(s, planner=["prm"]), "planner must be a str or None, not list"),
    (lambda s: softplan.run(s, follower=1), "follower must be a str or None"),
    (lambda s: softplan.run(s, return_mode=None), "return_mode must be a str"),
    (lambda s: softplan.run(s, on_step=3), "on_step must be callable"),
    (lambda s: softplan.run(s, max_wall_seconds="1"), "max_wall_seconds must be a number"),
    (lambda s: softplan.run(s, roadmap_cache=1), "roadmap_cache must be a str"),
    (lambda s: softplan.Simulator("scenes/narrow_gap.yaml"), "incompatible"),
    (lambda s: softplan.Simulator(s, backend=1), "incompatible"),
    (lambda s: softplan.Simulator(s).step("10"), "incompatible"),
])
def test_a_wrong_argument_type_is_a_type_error(scenes, call, fragment):
    scene = softplan.load_scene(scenes / "drop_low_pressure.yaml")
    with pytest.raises(TypeError, match=fragment):
        call(scene)


@pytest.mark.skipif("every" not in inspect.signature(softplan.run).parameters,
                    reason="run(every=) is not in this build")
@pytest.mark.parametrize("every", ["2", 2.5])
def test_a_wrong_type_for_every_is_a_type_error(scenes, every):
    scene = softplan.load_scene(scenes / "drop_low_pressure.yaml")
    with pytest.raises(TypeError):
        softplan.run(scene, every=every)


@pytest.mark.parametrize("call, fragment", [
    (lambda s: softplan.run(s, seed=-1), r"seed must be in \[0, 2\*\*32\), got -1"),
    (lambda s: softplan.run(s, seed=2**32), "seed must be in"),
    (lambda s: softplan.run(s, planner="rrt_star"), "unknown planner `rrt_star`"),
    (lambda s: softplan.run(s, follower="teleport"), "unknown follower `teleport`"),
    (lambda s: softplan.run(s, return_mode="fly"), "unknown return mode `fly`"),
    (lambda s: softplan.run(s, max_wall_seconds=-1.0), "max_wall_seconds must be"),
    (lambda s: softplan.Simulator(s).step(-1), "n must be >= 0"),
    (lambda s: softplan.Simulator(s).step(1, dt=0.0), "dt must be a positive"),
])
def test_a_bad_value_is_a_value_error(scenes, call, fragment):
    scene = softplan.load_scene(scenes / "drop_low_pressure.yaml")
    with pytest.raises(ValueError, match=fragment):
        call(scene)


@pytest.mark.parametrize("call", [
    lambda s: softplan.run(s, backend="physx"),
    lambda s: softplan.Simulator(s, backend="physx"),
])
def test_an_unknown_backend_is_a_located_scene_error(scenes, call):
    scene = softplan.load_scene(scenes / "drop_low_pressure.yaml")
    with pytest.raises(softplan.SceneError) as caught:
        call(scene)
    assert isinstance(caught.value, ValueError) and not isinstance(caught.value, OSError)
    (message,) = caught.value.diagnostics
    assert "physx" in message and "native" in message and "bullet" in message


def test_numpy_values_are_accepted_as_override_values(scenes):
    scene = softplan.load_scene(scenes / "narrow_gap.yaml")
    edited = scene.with_overrides({"planner.seed": np.int64(7), "task.goal": np.array([1.0, 0, 0])})
    assert edited.seed == 7 and edited.task["goal"] == (1.0, 0.0, 0.0)


def test_path_like_scene_paths_are_accepted(scenes):
    by_str = softplan.load_scene(str(scenes / "narrow_gap.yaml"))
    by_path = softplan.load_scene(pathlib.Path(scenes / "narrow_gap.yaml"))
    assert by_str == by_path
