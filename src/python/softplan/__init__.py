"""softplan: motion planning for physically simulated pressurized soft bodies.

    import softplan
    scene = softplan.load_scene("scenes/narrow_gap.yaml")
    stiffer = scene.with_overrides({"body.stiffness": 2000})
    result = softplan.run(stiffer, seed=3)
    result.success, result.report["max_spring_strain"], result.trajectory["centroid"].shape

    sim = softplan.Simulator(scene, backend="bullet")
    sim.step(1000)                      # GIL released while it simulates
    sim.positions                       # NumPy (N, 3), metres

SI units throughout. docs/python.md describes every call.
"""
import json as _json
import numbers as _numbers
import os as _os

from . import _softplan
from ._softplan import SceneError, Simulator, Snapshot
from ._errors import SceneFileNotFoundError, SceneIsADirectoryError

__version__ = _softplan.__version__
__all__ = ["load_scene", "Scene", "SceneError", "Simulator", "Snapshot", "run", "RunResult"]
__all__ += ["NodeRecord", "read_nodes", "render"]  # the body's state and images (below)
__all__ += ["SceneFileNotFoundError", "SceneIsADirectoryError"]

Scene = _softplan.Scene


def _check_type(name, value, types, what):
    """Raises TypeError unless value is one of types (bool is no int here)."""
    if not isinstance(value, types) or (isinstance(value, bool) and bool not in types):
        raise TypeError(f"{name} must be {what}, not {type(value).__name__}")


def _check_optional_str(name, value):
    if value is not None:
        _check_type(name, value, (str,), "a str or None")


def load_scene(path):
    """Loads and validates a scene file (every check `softplan validate` makes).

    Raises SceneError (a ValueError), whose .diagnostics are the located messages
    ("file:line:col: error: ..."); SceneFileNotFoundError (also a FileNotFoundError) when the
    scene or a mesh file it names does not exist, SceneIsADirectoryError for a folder; TypeError
    unless path is a str or os.PathLike.
    """
    _check_type("path", path, (str, _os.PathLike), "a str or os.PathLike")
    return _softplan._load_scene(_os.fspath(path))


def _plain(value):
    """NumPy scalars and arrays as the Python numbers and lists JSON writes (a sweep's values)."""
    if hasattr(value, "tolist"):
        return value.tolist()
    raise TypeError(f"Object of type {type(value).__name__} is not JSON serializable")


def _with_overrides(self, overrides):
    """A new Scene with keys set as if the file said so: {"body.stiffness": 500,
    "task.goal": [1.2, 0, 0], "obstacles.0.friction": 0.2}. Values are validated exactly as in
    a file; an invalid one raises SceneError located at "<override KEY>"."""
    if not hasattr(overrides, "items"):
        raise TypeError(f"overrides must be a mapping, not {type(overrides).__name__}")
    for key in overrides:
        _check_type("an override key", key, (str,), "a str")
    pairs = [(key, _json.dumps(value, default=_plain)) for key, value in overrides.items()]
    return self._with_overrides(pairs)


Scene.with_overrides = _with_overrides


# ---- The body's state and images: NodeRecord, read_nodes, render (docs/python.md) ---------------
import struct as _struct

import numpy as _np

# record= refuses a run whose record could exceed this (simulation.max_time / dt steps).
_DEFAULT_MAX_RECORD_BYTES = 2 * 1024 ** 3


class NodeRecord:
    """The body's nodes at step 0, every `every`-th step and the run's last step:
    .times (T,) s, .steps (T,) int64 record index, .positions (T, n, 3) m, .velocities
    (T, n, 3) m/s or None, .faces (F, 3) int32 surface triangles, .masses (n,) kg (the
    lumped node masses: the trajectory's centroid is the mass-weighted mean), .every."""

    def __init__(self, times, steps, positions, velocities, faces, masses, every, scene=None):
        self.times = times
        self.steps = steps
        self.positions = positions
        self.velocities = velocities
        self.faces = faces
        self.masses = masses
        self.every = every
        self._scene = scene  # what softplan.render draws the record in (None: read from a file)
        self._world_times = times  # the simulator's clock (moving obstacles); a restore rewinds it

    def __len__(self):
        return len(self.times)

    def __repr__(self):
        n = self.positions.shape[1] if self.positions.ndim == 3 else 0
        return (f"<softplan.NodeRecord {len(self)} states of {n} nodes, every {self.every} "
                f"steps{', with velocities' if self.velocities is not None else ''}>")


def _check_every(every):
    if isinstance(every, bool) or not isinstance(every, (int, _np.integer)):
        raise TypeError(f"every must be an int, not {type(every).__name__}")
    if every < 1:
        raise ValueError(f"every must be a whole number >= 1, got {every!r}")
    return int(every)


def _with_nodes(result, raw, scene):
    nodes = raw.get("nodes")
    if nodes is not None:
        result.nodes = NodeRecord(nodes["times"], nodes["steps"], nodes["positions"],
                                  nodes["velocities"], nodes["faces"], nodes["masses"],
                                  nodes["every"], scene)
        result.nodes._world_times = nodes["world_times"]
    return result


_NODES_MAGIC = b"SPNODES\0"
_NODES_HEADER = _struct.Struct("<8sIIIIq")  # magic, version, flags, #V, #F, every


def read_nodes(path):
    """Reads RUN_DIR/nodes.bin (`softplan run --record-nodes N`) into a NodeRecord.
    FileNotFoundError for a missing file; ValueError naming the file and the byte offset for a
    file that is not a node record, is cut short or holds inconsistent values."""
    path = str(path)
    with open(path, "rb") as f:
        data = f.read()

    def bad(offset, why):
        return ValueError(f"{path}: byte {offset}: {why}")

    if len(data) < _NODES_HEADER.size:
        raise bad(len(data), f"the file ends inside the {_NODES_HEADER.size}-byte header")
    magic, version, flags, n, nf, every = _NODES_HEADER.unpack_from(data, 0)
    if magic != _NODES_MAGIC:
        raise bad(0, "not a softplan node record (no SPNODES magic)")
    if version != 1:
        raise bad(8, f"version {version}; this reader knows version 1")
    if flags & ~1:
        raise bad(12, f"unknown flags {flags:#x}")
    if every < 1:
        raise bad(24, f"every = {every}, expected >= 1")
    offset = _NODES_HEADER.size
    header_end = offset + 8 * n + 12 * nf
    if header_end > len(data):
        raise bad(len(data), f"the file ends inside the header ({n} masses, {nf} faces need "
                             f"{header_end} bytes)")
    masses = _np.frombuffer(data, "<f8", n, offset).astype(_np.float64)
    faces_offset = offset + 8 * n
    faces = _np.frombuffer(data, "<u4", 3 * nf, faces_offset).reshape(nf, 3)
    if nf and int(faces.max()) >= n:
        k = int(_np.argmax(faces.reshape(-1) >= n))
        raise bad(faces_offset + 4 * k, f"face index {int(faces.reshape(-1)[k])} >= #V = {n}")
    velocities = bool(flags & 1)
    record = 16 + 24 * n * (2 if velocities else 1)
    body = len(data) - header_end
    count, rest = divmod(body, record)
    if rest:
        raise bad(header_end + count * record,
                  f"the file ends inside record {count} ({rest} of its {record} bytes)")
    layout = [("step", "<i8"), ("time", "<f8"), ("x", "<f8", (n, 3))]
    if velocities:
        layout.append(("v", "<f8", (n, 3)))
    records = _np.frombuffer(data, _np.dtype(layout), count, header_end)
    steps = records["step"].astype(_np.int64)
    times = records["time"].astype(_np.float64)
    positions = _np.ascontiguousarray(records["x"], dtype=_np.float64)
    for k in range(count):
        at = header_end + k * record
        if steps[k] < 0 or (k > 0 and steps[k] <= steps[k - 1]):
            raise bad(at, f"record {k}: step {int(steps[k])} does not follow the one before")
        if not _np.isfinite(times[k]):
            raise bad(at + 8, f"record {k}: time is not finite")
    if not _np.isfinite(positions).all():
        k = int(_np.argmax(~_np.isfinite(positions).reshape(count, -1).all(axis=1)))
        raise bad(header_end + k * record + 16, f"record {k}: a position is not finite")
    v = _np.ascontiguousarray(records["v"], dtype=_np.float64) if velocities else None
    return NodeRecord(times, steps, positions, v, faces.astype(_np.int32), masses, every)


def render(state, width=640, height=480, camera=None, frame=-1):
    """A picture of the body in its scene, (height, width, 3) uint8, drawn headless by the
    renderer of `softplan run --frames` (as with --no-hud: no colour bar or heads-up line).
    state: a Scene (its initial state), a Simulator (its current state) or a RunResult run with
    record= (frame indexes result.nodes). camera: None (the scene's camera, as the CLI) or
    {"eye": [x, y, z], "target": [x, y, z], "up": [x, y, z], "fov_deg": f} (up and fov_deg
    optional: against gravity, the scene's field of view). The GIL is released while it draws."""
    if isinstance(width, bool) or isinstance(height, bool) or not all(
            isinstance(v, (int, _np.integer)) for v in (width, height)):
        raise ValueError("width and height must be whole numbers in [1, 16384]")
    if isinstance(state, Scene):
        state = Simulator(state)
    if isinstance(state, Simulator):
        return state._render(int(width), int(height), camera)
    if isinstance(state, RunResult):
        nodes = state.nodes
        if nodes is None:
            raise ValueError("the run recorded no nodes: run it with record=\"nodes\"")
        if nodes._scene is None:
            raise ValueError("this RunResult does not know its scene")
        if isinstance(frame, bool) or not isinstance(frame, (int, _np.integer)):
            raise ValueError(f"frame must be a whole number, got {frame!r}")
        if not -len(nodes) <= frame < len(nodes):
            raise ValueError(f"frame {frame} is outside the record's {len(nodes)} states")
        time = float(nodes._world_times[frame])
        return _softplan._render_positions(nodes._scene, nodes.positions[frame], time,
                                           int(width), int(height), camera, nodes.positions[0])
    raise ValueError(
        f"render takes a Scene, a Simulator or a RunResult, not {type(state).__name__}")
# ---- end of the body's state and images ----------------------------------------------------------


class RunResult:
    """What a run produced: .report (the dict `softplan run` writes as report.json),
    .trajectory (NumPy columns, one row per recorded state), .roadmap (milestones (M, 3),
    edges (E, 2), path ids and positions; None for a free run)."""

    def __init__(self, raw):
        self.report_json = raw["report_json"]
        self.report = _json.loads(self.report_json)
        self.trajectory = raw["trajectory"]
        self.roadmap = raw["roadmap"]
        # name -> (N_i, 3) float64: each soft obstacle's nodes as the run left them ({} if none)
        self.soft_obstacle_positions = dict(raw.get("soft_obstacle_positions", {}))

    @property
    def outcome(self):
        """report["outcome"]: "success", "completed", "time_budget", "tunnelled", ..."""
        return self.report["outcome"]

    @property
    def success(self):
        """report["success"]: whether the run did what it was asked."""
        return self.report["success"]

    @property
    def exit_code(self):
        """report["exit_code"]: the code `softplan run` would exit with."""
        return self.report["exit_code"]

    @property
    def soft_obstacles(self):
        """report["soft_obstacles"]: per soft obstacle (scene order) its name, max_spring_strain,
        min_volume_ratio, max_displacement (m) and energy_absorbed (J); [] in a rigid world."""
        return self.report["soft_obstacles"]

    @property
    def body(self):
        """report["body"]: the body's kind ("pressure" or "volumetric") and element count; for a
        volumetric body also max_principal_strain and min_element_volume_ratio, each
        {value, where: {element, position (m), time (s)}}: its worst element over the run."""
        return self.report["body"]

    def __repr__(self):
        return f"<softplan.RunResult {self.outcome}: {self.report['message']}>"


def run(scene, backend=None, planner=None, follower=None, seed=None, return_mode="drive",
        on_step=None, max_wall_seconds=None, roadmap_cache=None, record=None, every=1,
        max_record_bytes=_DEFAULT_MAX_RECORD_BYTES):
    """Runs a scene as `softplan run` does (the same trajectory, bit for bit) and returns a
    RunResult. on_step(record) is called with a dict per recorded state (time, centroid,
    volume_ratio, max_spring_strain, contacts, segment_from, ...); an exception it raises (or
    Ctrl-C) stops the run at its next step and is raised when the run returns.
    max_wall_seconds overrides simulation.max_wall_seconds (outcome "time_budget" when it runs
    out); roadmap_cache is a folder for `--roadmap-cache`'s initial roadmaps.
    A wrong argument type raises TypeError, a bad value ValueError (SceneError for a value the
    scene refuses, e.g. an unknown backend)."""
    _check_type("scene", scene, (Scene,), "a softplan.Scene")
    for name, value in (("backend", backend), ("planner", planner), ("follower", follower)):
        _check_optional_str(name, value)
    _check_type("return_mode", return_mode, (str,), "a str")
    if seed is not None:
        _check_type("seed", seed, (_numbers.Integral,), "an int or None")
        seed = int(seed)
        if not 0 <= seed < 2**32:
            raise ValueError(f"seed must be in [0, 2**32), got {seed}")
    if on_step is not None and not callable(on_step):
        raise TypeError(f"on_step must be callable or None, not {type(on_step).__name__}")
    if max_wall_seconds is not None:
        _check_type("max_wall_seconds", max_wall_seconds, (_numbers.Real,), "a number or None")
        max_wall_seconds = float(max_wall_seconds)
    if roadmap_cache is not None:
        _check_type("roadmap_cache", roadmap_cache, (str, _os.PathLike), "a str, os.PathLike or None")
        roadmap_cache = _os.fspath(roadmap_cache)
    every = _check_every(every)
    raw = _softplan._run(scene, backend or "", planner, follower, seed, return_mode, on_step,
                         max_wall_seconds, roadmap_cache or "", record, every,
                         float(max_record_bytes))
    return _with_nodes(RunResult(raw), raw, scene)


RunResult.nodes = None  # a NodeRecord when run with record= (see the block above)
