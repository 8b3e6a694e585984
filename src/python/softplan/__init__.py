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

from . import _softplan
from ._softplan import SceneError, Simulator, Snapshot

__version__ = _softplan.__version__
__all__ = ["load_scene", "Scene", "SceneError", "Simulator", "Snapshot", "run", "RunResult"]

Scene = _softplan.Scene


def load_scene(path):
    """Loads and validates a scene file (every check `softplan validate` makes).

    Raises SceneError, whose .diagnostics are the located messages ("file:line:col: error: ...").
    """
    return _softplan._load_scene(str(path))


def _with_overrides(self, overrides):
    """A new Scene with keys set as if the file said so: {"body.stiffness": 500,
    "task.goal": [1.2, 0, 0], "obstacles.0.friction": 0.2}. Values are validated exactly as in
    a file; an invalid one raises SceneError located at "<override KEY>"."""
    pairs = [(str(key), _json.dumps(value)) for key, value in dict(overrides).items()]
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
        return self.report["outcome"]

    @property
    def success(self):
        return self.report["success"]

    @property
    def exit_code(self):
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
    out); roadmap_cache is a folder for `--roadmap-cache`'s initial roadmaps."""
    return RunResult(_softplan._run(scene, backend or "", planner, follower, seed, return_mode,
                                    on_step, max_wall_seconds, roadmap_cache or ""))
