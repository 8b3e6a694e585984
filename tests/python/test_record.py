"""The body's state: softplan.run(record=...) against `softplan run --record-nodes N` (nodes.bin),
the run's own trajectory.csv and frames.bin, and read_nodes on damaged files."""
import struct
import subprocess

import numpy as np
import pytest

import softplan


@pytest.fixture
def short_drop(scenes, tmp_path):
    """drop_low_pressure cut to 0.3 s of simulated time (about 155 steps), as a file for the
    CLI."""
    text = (scenes / "drop_low_pressure.yaml").read_text()
    assert "max_time: 3.0" in text
    path = tmp_path / "short_drop.yaml"
    path.write_text(text.replace("max_time: 3.0", "max_time: 0.3"))
    return path


def cli_run(cli, scene, out, *args):
    done = subprocess.run([cli, "run", str(scene), "--out", str(out), *args],
                          capture_output=True, text=True, check=False)
    assert done.returncode == 0, done.stderr
    return done


def read_frame_log(path):
    """frames.bin's frames (docs/rendering.md): [(time, positions float32 (#V, 3))]."""
    data = path.read_bytes()
    assert data[:8] == b"SPFRAMES"
    at = 12
    (name_length,) = struct.unpack_from("<I", data, at)
    at += 4 + name_length + 16
    nodes, faces = struct.unpack_from("<II", data, at)
    at += 8 + 12 * faces
    frames = []
    while at < len(data):
        tag, size = struct.unpack_from("<BI", data, at)
        at += 5
        if tag == ord("F"):
            (time,) = struct.unpack_from("<d", data, at)
            x = np.frombuffer(data, "<f4", 3 * nodes, at + 8).reshape(nodes, 3)
            frames.append((time, x))
        at += size
    return frames


def test_python_record_equals_the_cli_nodes_bin(short_drop, cli, tmp_path):
    every = 7
    result = softplan.run(softplan.load_scene(short_drop), record="nodes_and_velocities",
                          every=every)
    cli_run(cli, short_drop, tmp_path / "run", "--record-nodes", str(every),
            "--record-velocities")
    mine, theirs = result.nodes, softplan.read_nodes(tmp_path / "run" / "nodes.bin")
    steps = len(result.trajectory["time"]) - 1
    # Step 0, every 7th, and the last.
    expected = sorted(set(range(0, steps + 1, every)) | {steps})
    assert list(mine.steps) == expected
    assert mine.positions.shape == (len(expected), 642, 3)
    assert mine.velocities.shape == mine.positions.shape
    assert mine.positions.dtype == np.float64 and mine.faces.dtype == np.int32
    for name in ("times", "steps", "positions", "velocities", "faces", "masses"):
        assert np.array_equal(getattr(mine, name), getattr(theirs, name)), name  # bit-exact
    assert mine.every == theirs.every == every
    assert np.array_equal(mine.times, result.trajectory["time"][mine.steps])


def test_positions_agree_with_trajectory_and_frames(short_drop, cli, tmp_path):
    out = tmp_path / "run"
    cli_run(cli, short_drop, out, "--record-nodes", "1", "--frames", "--no-hud", "--width", "64",
            "--height", "48")
    nodes = softplan.read_nodes(out / "nodes.bin")
    assert nodes.velocities is None
    rows = np.loadtxt(out / "trajectory.csv", delimiter=",", skiprows=1, ndmin=2)
    assert len(rows) == len(nodes)  # every=1: one state per trajectory row, in order
    assert np.array_equal(rows[:, 0], nodes.times)
    # trajectory.csv's centroid is mass-weighted; summation order differs: 1e-12 m.
    centroid = (nodes.positions * nodes.masses[None, :, None]).sum(axis=1) / nodes.masses.sum()
    assert np.abs(centroid - rows[:, 1:4]).max() < 1e-12
    frames = read_frame_log(out / "frames.bin")
    assert len(frames) == 10  # floor(0.3 s · 30 fps) + 1
    by_time = {t: k for k, t in enumerate(nodes.times)}
    for time, x in frames:
        k = by_time[time]  # each frame was taken at a recorded step, at the same run clock
        assert np.abs(nodes.positions[k] - x.astype(np.float64)).max() < 1e-6


def test_record_arguments_are_checked(short_drop):
    scene = softplan.load_scene(short_drop)
    assert softplan.run(scene).nodes is None
    for every in (0, -3):
        with pytest.raises(ValueError, match="every"):
            softplan.run(scene, record="nodes", every=every)
    for every in (1.5, True, "2"):
        with pytest.raises(TypeError, match="every"):
            softplan.run(scene, record="nodes", every=every)
    with pytest.raises(ValueError, match="record"):
        softplan.run(scene, record="pixels")
    # 0.3 s at dt ≈ 1.9 ms is about 155 states of 642 × 24 bytes: far over 1 MB.
    with pytest.raises(ValueError, match="max_record_bytes"):
        softplan.run(scene, record="nodes", max_record_bytes=1e6)


def test_cli_flag_is_checked_and_moved_aside(short_drop, cli, tmp_path):
    out = tmp_path / "run"
    done = subprocess.run([cli, "run", str(short_drop), "--out", str(out), "--record-nodes", "0"],
                          capture_output=True, text=True, check=False)
    assert done.returncode == 2 and "--record-nodes" in done.stderr
    assert not (out / "nodes.bin").exists()
    done = cli_run(cli, short_drop, out, "--record-velocities")
    assert "--record-velocities: has no effect without --record-nodes" in done.stderr
    assert not (out / "nodes.bin").exists()
    cli_run(cli, short_drop, out, "--record-nodes", "50")
    first = softplan.read_nodes(out / "nodes.bin")
    assert list(first.steps[:4]) == [0, 50, 100, 150] and len(first.steps) == 5
    assert 150 < first.steps[-1] < 200  # the last step (0.3 s at dt ≈ 1.9 ms)
    # A run without the flag moves the earlier run's nodes.bin aside with its other files.
    cli_run(cli, short_drop, out)
    assert not (out / "nodes.bin").exists()
    moved = softplan.read_nodes(out / "previous" / "nodes.bin")
    assert np.array_equal(moved.positions, first.positions)


def write_nodes(path, n=4, faces=((0, 1, 2), (0, 2, 3)), records=3, velocities=False):
    header = struct.pack("<8sIIIIq", b"SPNODES\0", 1, 1 if velocities else 0, n, len(faces), 2)
    header += struct.pack(f"<{n}d", *([0.25] * n))
    header += b"".join(struct.pack("<3I", *f) for f in faces)
    body = b""
    for k in range(records):
        body += struct.pack("<qd", 2 * k, 0.01 * k) + np.arange(3 * n, dtype="<f8").tobytes()
        if velocities:
            body += np.ones(3 * n, dtype="<f8").tobytes()
    path.write_bytes(header + body)
    return len(header), 16 + 24 * n * (2 if velocities else 1)


def test_read_nodes_reads_what_the_table_says(tmp_path):
    path = tmp_path / "nodes.bin"
    write_nodes(path, velocities=True)
    nodes = softplan.read_nodes(path)
    assert list(nodes.steps) == [0, 2, 4] and np.allclose(nodes.times, [0, 0.01, 0.02])
    assert nodes.positions.shape == (3, 4, 3) and nodes.positions[1, 1, 0] == 3.0
    assert np.array_equal(nodes.velocities, np.ones((3, 4, 3)))
    assert nodes.faces.tolist() == [[0, 1, 2], [0, 2, 3]] and nodes.every == 2


def test_read_nodes_locates_damage(tmp_path):
    path = tmp_path / "nodes.bin"
    with pytest.raises(FileNotFoundError):
        softplan.read_nodes(tmp_path / "missing.bin")
    header, record = write_nodes(path)
    whole = path.read_bytes()
    cases = [
        (whole[:10], "byte 10: the file ends inside the 32-byte header"),
        (whole[:header - 4], f"byte {header - 4}: the file ends inside the header"),
        (whole[:-5], f"byte {header + 2 * record}: the file ends inside record 2"),
        (b"SPFRAMES" + whole[8:], "byte 0: not a softplan node record"),
        (whole[:8] + struct.pack("<I", 9) + whole[12:], "byte 8: version 9"),
    ]
    garbled = bytearray(whole)
    struct.pack_into("<I", garbled, 32 + 8 * 4 + 4, 7)  # a face's second index past #V = 4
    cases.append((bytes(garbled), f"byte {32 + 8 * 4 + 4}: face index 7"))
    garbled = bytearray(whole)
    struct.pack_into("<q", garbled, header + record, 0)  # record 1 repeats step 0
    cases.append((bytes(garbled), f"byte {header + record}: record 1: step 0 does not follow"))
    garbled = bytearray(whole)
    struct.pack_into("<d", garbled, header + 16 + 8, float("nan"))
    cases.append((bytes(garbled), f"byte {header + 16}: record 0: a position is not finite"))
    for data, message in cases:
        path.write_bytes(data)
        with pytest.raises(ValueError) as error:
            softplan.read_nodes(path)
        assert str(error.value).startswith(f"{path}: {message}"), str(error.value)
