"""softplan.Scene pickles as its YAML text, overrides and folder: the same runs after a round
trip, in another working folder, after the file changed or moved, and in a multiprocessing.Pool."""
import multiprocessing
import pickle
import shutil

import pytest

import softplan
from same_run import assert_same_run, essence

SMALL_BODY = {"body.mesh": {"type": "icosphere", "level": 2, "radius": 0.25}}


def run_one(scene):
    """A Pool worker: what the run gave, as plain picklable values."""
    return essence(softplan.run(scene))


@pytest.fixture
def plate_hole_copy(scenes, tmp_path):
    """plate_hole.yaml and its mesh copied into a folder of their own: a scene with a relative mesh
    path that a test may change, move or delete."""
    shutil.copytree(scenes / "meshes", tmp_path / "meshes")
    shutil.copy(scenes / "plate_hole.yaml", tmp_path / "plate_hole.yaml")
    return tmp_path / "plate_hole.yaml"


def test_a_round_trip_gives_an_equal_scene_and_the_same_run(scenes):
    scene = softplan.load_scene(scenes / "narrow_gap.yaml").with_overrides(SMALL_BODY)
    back = pickle.loads(pickle.dumps(scene))
    assert back == scene and hash(back) == hash(scene) and back is not scene
    assert back.path == scene.path and back.overrides == scene.overrides
    assert back.settings == scene.settings and back.notices == scene.notices
    assert back != softplan.load_scene(scenes / "narrow_gap.yaml")  # overrides count
    assert_same_run(softplan.run(back), softplan.run(scene))


def test_the_scene_file_may_change_or_vanish_after_pickling(plate_hole_copy):
    scene = softplan.load_scene(plate_hole_copy).with_overrides({"simulation.max_time": 0.5})
    data = pickle.dumps(scene)
    plate_hole_copy.write_text(plate_hole_copy.read_text().replace("plate_hole", "renamed"))
    changed = pickle.loads(data)
    assert changed == scene and changed.name == scene.name == "plate_hole"
    plate_hole_copy.unlink()
    gone = pickle.loads(data)
    assert gone == scene
    assert_same_run(softplan.run(gone), softplan.run(scene))


def test_meshes_resolve_against_the_original_folder_from_any_working_folder(
        plate_hole_copy, tmp_path, monkeypatch):
    monkeypatch.chdir(plate_hole_copy.parent)
    scene = softplan.load_scene("plate_hole.yaml").with_overrides({"simulation.max_time": 0.5})
    assert scene.obstacles[0]["path"] == "meshes/plate_hole.dae"
    data = pickle.dumps(scene)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    back = pickle.loads(data)
    assert back == scene
    # The relative spelling no longer names the file from here: the absolute one is used.
    assert back.path == str(plate_hole_copy)
    assert back.obstacles[0]["path"] == str(plate_hole_copy.parent / "meshes" / "plate_hole.dae")
    report, columns, roadmap = essence(softplan.run(back))
    monkeypatch.chdir(plate_hole_copy.parent)
    expected_report, expected_columns, expected_roadmap = essence(softplan.run(scene))
    expected_report["scene"] = report["scene"]  # the scene file's spelling, nothing else
    assert_same_run((report, columns, roadmap),
                    (expected_report, expected_columns, expected_roadmap))


def test_a_changed_mesh_is_an_error_not_a_different_scene(plate_hole_copy):
    scene = softplan.load_scene(plate_hole_copy)
    data = pickle.dumps(scene)
    mesh = plate_hole_copy.parent / "meshes" / "plate_hole.dae"
    # The plate a little smaller: the same file otherwise, still a valid mesh.
    mesh.write_text(mesh.read_text().replace(" 1.2 ", " 1.1 "))
    assert softplan.load_scene(plate_hole_copy) != scene
    with pytest.raises(softplan.SceneError, match="a mesh file changed since this scene was pick"):
        pickle.loads(data)
    mesh.unlink()
    with pytest.raises(softplan.SceneFileNotFoundError) as caught:
        pickle.loads(data)
    assert caught.value.filename == str(mesh)


def test_a_state_of_another_version_is_refused(scenes):
    scene = softplan.load_scene(scenes / "narrow_gap.yaml")
    cls, args, state = scene.__reduce_ex__(2)[:3]
    assert state[0] == 1
    with pytest.raises(ValueError, match="not a pickled softplan.Scene of this softplan version"):
        pickle.loads(pickle.dumps(scene).replace(b"K\x01", b"K\x07", 1))


def test_a_pool_of_two_processes_gives_the_in_process_runs(scenes):
    runs = [softplan.load_scene(scenes / "narrow_gap.yaml").with_overrides(SMALL_BODY),
            softplan.load_scene(scenes / "plate_hole.yaml").with_overrides(
                {"simulation.max_time": 0.5})]
    with multiprocessing.get_context("fork").Pool(2) as pool:
        from_pool = pool.map(run_one, runs)
    for scene, pooled in zip(runs, from_pool):
        assert_same_run(pooled, run_one(scene))
