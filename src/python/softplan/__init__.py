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


class RunResult:
    """What a run produced: .report (the dict `softplan run` writes as report.json),
    .trajectory (NumPy columns, one row per recorded state), .roadmap (milestones (M, 3),
    edges (E, 2), path ids and positions; None for a free run)."""

    def __init__(self, raw):
        self.report_json = raw["report_json"]
        self.report = _json.loads(self.report_json)
        self.trajectory = raw["trajectory"]
        self.roadmap = raw["roadmap"]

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

    def __repr__(self):
        return f"<softplan.RunResult {self.outcome}: {self.report['message']}>"


def run(scene, backend=None, planner=None, follower=None, seed=None, return_mode="drive",
        on_step=None, max_wall_seconds=None, roadmap_cache=None):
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
    return RunResult(_softplan._run(scene, backend or "", planner, follower, seed, return_mode,
                                    on_step, max_wall_seconds, roadmap_cache or ""))
