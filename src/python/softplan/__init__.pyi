# Type stubs of the softplan package (PEP 561: py.typed ships beside them); docs/python.md
# describes every call. The node records and images (NodeRecord, read_nodes, render, run's
# record= and every=) are described in the section on the state.
import os
from typing import Any, Callable, Dict, List, Literal, Mapping, Optional, Union

import numpy as np
from numpy.typing import NDArray

from ._errors import SceneError as SceneError
from ._errors import SceneFileNotFoundError as SceneFileNotFoundError
from ._errors import SceneIsADirectoryError as SceneIsADirectoryError
from ._softplan import Scene as Scene
from ._softplan import Simulator as Simulator
from ._softplan import Snapshot as Snapshot

__version__: str
__all__: List[str]

_StepRecord = Dict[str, Any]

def load_scene(path: Union[str, os.PathLike[str]]) -> Scene: ...

class NodeRecord:
    times: NDArray[np.float64]
    steps: NDArray[np.int64]
    positions: NDArray[np.float64]
    velocities: Optional[NDArray[np.float64]]
    faces: NDArray[np.int32]
    masses: NDArray[np.float64]
    every: int
    def __len__(self) -> int: ...

class RunResult:
    report_json: str
    report: Dict[str, Any]
    trajectory: Dict[str, NDArray[Any]]
    roadmap: Optional[Dict[str, NDArray[Any]]]
    nodes: Optional[NodeRecord]
    soft_obstacle_positions: Dict[str, NDArray[np.float64]]
    def __init__(self, raw: Mapping[str, Any]) -> None: ...
    @property
    def outcome(self) -> str: ...
    @property
    def success(self) -> bool: ...
    @property
    def exit_code(self) -> int: ...
    @property
    def soft_obstacles(self) -> List[Dict[str, Any]]: ...
    @property
    def body(self) -> Dict[str, Any]: ...

def run(
    scene: Scene,
    backend: Optional[str] = None,
    planner: Optional[str] = None,
    follower: Optional[str] = None,
    seed: Optional[int] = None,
    return_mode: str = "drive",
    on_step: Optional[Callable[[_StepRecord], object]] = None,
    max_wall_seconds: Optional[float] = None,
    roadmap_cache: Union[str, os.PathLike[str], None] = None,
    *,
    record: Optional[Literal["nodes", "nodes_and_velocities"]] = None,
    every: int = 1,
    max_record_bytes: float = ...,
) -> RunResult: ...
def read_nodes(path: Union[str, os.PathLike[str]]) -> NodeRecord: ...
def render(
    state: Union[Scene, Simulator, RunResult],
    width: int = 640,
    height: int = 480,
    camera: Optional[Mapping[str, Any]] = None,
    frame: int = -1,
) -> NDArray[np.uint8]: ...
