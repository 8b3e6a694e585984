"""softplan.render: the CLI's frame renderer into NumPy, compared pixel for pixel with the PNGs of
`softplan run --frames --no-hud`."""
import struct
import subprocess
import zlib

import numpy as np
import pytest

import softplan

WIDTH, HEIGHT = 160, 120


@pytest.fixture
def short_drop(scenes, tmp_path):
    """drop_low_pressure cut to 0.3 s of simulated time: the ball falls, frames 0..9."""
    text = (scenes / "drop_low_pressure.yaml").read_text()
    path = tmp_path / "short_drop.yaml"
    path.write_text(text.replace("max_time: 3.0", "max_time: 0.3"))
    return path


def read_png(path):
    """An 8-bit RGB PNG as (H, W, 3) uint8 (filters None, Sub and Up: what softplan writes)."""
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    at, idat, width, height = 8, b"", 0, 0
    while at < len(data):
        (length,) = struct.unpack_from(">I", data, at)
        kind = data[at + 4:at + 8]
        chunk = data[at + 8:at + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack_from(">IIBB", chunk)
            assert (depth, colour) == (8, 2), "8-bit RGB"
        elif kind == b"IDAT":
            idat += chunk
        at += 12 + length
    raw = np.frombuffer(zlib.decompress(idat), np.uint8).reshape(height, 1 + 3 * width)
    out = np.zeros((height, 3 * width), np.uint8)
    for y in range(height):
        kind, row = raw[y, 0], raw[y, 1:].astype(np.int64)
        if kind == 1:  # Sub: each byte adds the one 3 to its left
            row = np.cumsum(row.reshape(width, 3), axis=0).reshape(-1)
        elif kind == 2:  # Up
            row = row + (out[y - 1] if y > 0 else 0)
        else:
            assert kind == 0, f"PNG filter {kind}"
        out[y] = row % 256
    return out.reshape(height, width, 3)


def test_render_equals_the_cli_frames(short_drop, cli, tmp_path):
    out = tmp_path / "run"
    done = subprocess.run([cli, "run", str(short_drop), "--out", str(out), "--frames", "--no-hud",
                           "--width", str(WIDTH), "--height", str(HEIGHT)],
                          capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    scene = softplan.load_scene(short_drop)
    result = softplan.run(scene, record="nodes")
    fps = 30.0
    times = result.nodes.times
    compared = 0
    for k in (0, 5, 9):
        # Frame k is the first state at or after k / fps (the recorder's rule).
        index = int(np.argmax(times * fps + 1e-6 >= k))
        png = read_png(out / "frames" / f"frame_{k:05d}.png")
        image = softplan.render(result, width=WIDTH, height=HEIGHT, frame=index)
        assert image.shape == (HEIGHT, WIDTH, 3) and image.dtype == np.uint8
        assert np.array_equal(image, png), f"frame {k}: {np.count_nonzero(image != png)} bytes"
        compared += 1
    assert compared == 3
    # The scene's initial state and a fresh simulator's are frame 0.
    first = read_png(out / "frames" / "frame_00000.png")
    assert np.array_equal(softplan.render(scene, width=WIDTH, height=HEIGHT), first)
    assert np.array_equal(
        softplan.render(softplan.Simulator(scene), width=WIDTH, height=HEIGHT), first)
    # The ball has fallen between frames 0 and 9: the pictures differ.
    assert not np.array_equal(read_png(out / "frames" / "frame_00009.png"), first)


def test_camera_and_arguments(short_drop):
    scene = softplan.load_scene(short_drop)
    sim = softplan.Simulator(scene)
    default = softplan.render(sim, width=WIDTH, height=HEIGHT)
    # The scene file's camera given as a dict: the same picture.
    same = softplan.render(sim, width=WIDTH, height=HEIGHT,
                           camera={"eye": [3.0, 2.0, 4.0], "target": [0.0, 0.6, 0.0]})
    assert np.array_equal(same, default)
    above = softplan.render(sim, width=WIDTH, height=HEIGHT,
                            camera={"eye": [0, 5, 0.01], "target": [0, 0, 0], "up": [0, 0, -1],
                                    "fov_deg": 60})
    assert not np.array_equal(above, default)
    for bad in ({"eye": [1, 1, 1], "target": [1, 1, 1]}, {"eye": [1, 2], "target": [0, 0, 0]},
                {"eye": [1, 2, 3]}, {"eye": [1, 2, 3], "target": [0, 0, 0], "zoom": 2},
                {"eye": [1, 2, 3], "target": [0, 0, 0], "fov_deg": 180}, "front"):
        with pytest.raises(ValueError):
            softplan.render(sim, width=WIDTH, height=HEIGHT, camera=bad)
    for width, height in ((0, 10), (10, -1), (20000, 10), (1.5, 10)):
        with pytest.raises(ValueError):
            softplan.render(sim, width=width, height=height)
    with pytest.raises(ValueError, match="recorded no nodes"):
        softplan.render(softplan.run(scene))
    result = softplan.run(scene, record="nodes", every=50)
    with pytest.raises(ValueError, match="outside"):
        softplan.render(result, frame=len(result.nodes))
    assert np.array_equal(softplan.render(result, width=WIDTH, height=HEIGHT, frame=-1),
                          softplan.render(result, width=WIDTH, height=HEIGHT,
                                          frame=len(result.nodes) - 1))
    with pytest.raises(ValueError):
        softplan.render("scene.yaml")
