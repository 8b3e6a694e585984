"""A volumetric body's surface and strain from Python: Simulator.face_tets, .element_strain and
.face_strain (what frames colour each boundary face by), softplan.render drawing it as
`softplan run --frames` does, and the frame log / `view` saying the colours are principal strain."""
import struct
import subprocess

import numpy as np

import softplan
from test_render import read_png

WIDTH, HEIGHT = 160, 120
TET_SCENE = """softplan: 1
name: tet_block
world:
  bounds: {min: [-2, -2, -2], max: [2, 2, 2]}
  gravity: [0, 0, 0]
body:
  mesh: {type: tet_box, size: [0.6, 0.6, 0.6], resolution: 2}
  material: {model: corotated, youngs_modulus: 1.0e5, poisson_ratio: 0.3, density: 1000}
simulation: {dt: 1.0e-4, max_time: 0.04}
render: {width: 160, height: 120, fps: 30, camera: {position: [0, 0, 3], target: [0, 0, 0]}}
"""


def tet_scene_file(tmp_path):
    path = tmp_path / "tet_block.yaml"
    path.write_text(TET_SCENE)
    return path


def test_a_pressure_body_has_no_elements(scenes):
    sim = softplan.Simulator(softplan.load_scene(scenes / "drop_low_pressure.yaml"))
    for empty in (sim.face_tets, sim.element_strain, sim.face_strain):
        assert empty.shape == (0,)
    assert sim.face_tets.dtype == np.int32 and sim.element_strain.dtype == np.float64


def test_a_tet_body_shows_its_boundary_and_element_strain(tmp_path):
    sim = softplan.Simulator(softplan.load_scene(tet_scene_file(tmp_path)), backend="native")
    faces, face_tets = sim.faces, sim.face_tets
    # A 2 × 2 × 2-cell box: 8 cubes of 6 tets; each of the 6 sides is 4 squares of 2 triangles.
    assert faces.shape == (48, 3) and face_tets.shape == (48,)
    strain = sim.element_strain
    assert strain.shape == (48,)
    np.testing.assert_allclose(strain, 0.0, atol=1e-12)  # at rest
    np.testing.assert_array_equal(sim.face_strain, strain[face_tets])
    assert face_tets.min() >= 0 and face_tets.max() < 48
    # No triangle twice: the boundary only (an interior face would be shared by two elements).
    assert len({tuple(sorted(f)) for f in faces}) == 48


def test_frames_of_a_tet_body_are_principal_strain_and_match_render(tmp_path, cli):
    path = tet_scene_file(tmp_path)
    out = tmp_path / "run"
    done = subprocess.run([cli, "run", str(path), "--out", str(out), "--frames", "--no-hud"],
                          capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    log = (out / "frames.bin").read_bytes()
    assert log[:8] == b"SPFRAMES"
    assert struct.unpack_from("<I", log, 8)[0] == 3  # the version with a strain measure
    # softplan.render draws the scene's initial state as the run's first frame.
    image = softplan.render(softplan.load_scene(path), width=WIDTH, height=HEIGHT)
    png = read_png(out / "frames" / "frame_00000.png")
    assert np.array_equal(image, png), f"{np.count_nonzero(image != png)} bytes differ"
    # At rest the body is in the rest colour (blue over red) where it covers the middle.
    centre = image[50:70, 70:90].reshape(-1, 3).astype(int)
    assert (centre[:, 2] - centre[:, 0]).mean() > 60
    # The replay and the page read the log; run.glb says what its colours measure.
    replay = subprocess.run([cli, "render", str(out), "--out", str(tmp_path / "again")],
                            capture_output=True, text=True, check=False)
    assert replay.returncode == 0, replay.stderr
    assert (tmp_path / "again" / "frame_00000.png").exists()
    view = subprocess.run([cli, "view", str(out)], capture_output=True, text=True, check=False)
    assert view.returncode == 0, view.stderr
    assert b'"softplan_strain_measure":"principal strain"' in (out / "view" / "run.glb").read_bytes()
