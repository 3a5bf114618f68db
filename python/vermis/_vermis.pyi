"""Type stubs of the extension module vermis._vermis (see the package docs)."""

import pathlib
from os import PathLike
from typing import Any, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

F64 = npt.NDArray[np.float64]

#: The book's seven-point worm (a = 4, ideal spikes), as scene text.
BOOK_WORM: str
#: HILLY 1's gear-shifting climb of the stretched Example 2.36 hill, as scene text.
HILL_CLIMB: str

class SceneError(ValueError):
    """A scene refused; str() is the command line's message."""

    file: str
    line: Optional[int]
    column: Optional[int]
    field: str
    reason: str

class SimulationError(RuntimeError):
    """A simulation that blew up: when and why."""

class Scene:
    """A validated scene, with the text it was read from."""

    @staticmethod
    def load(path: Union[str, PathLike[str]]) -> Scene: ...
    @staticmethod
    def from_str(text: str, file: Union[str, PathLike[str]] = "<string>") -> Scene: ...
    def set(self, path: str, value: Union[float, int, str]) -> None:
        """Sets a written-out field by path (``worms[0].gait.amplitude``) and
        validates again; SceneError leaves the scene unchanged."""
    def copy(self) -> Scene: ...
    @property
    def text(self) -> str: ...
    @property
    def file(self) -> pathlib.Path: ...
    @property
    def name(self) -> str: ...
    @property
    def duration(self) -> float: ...
    @property
    def dt(self) -> float: ...
    @property
    def worms(self) -> list[str]: ...
    @property
    def points(self) -> list[int]: ...

def sweep(scene: str, param: list[str], out: str, duration: Optional[float] = None, shard: Optional[str] = None) -> str:
    """`vermis sweep`; the path of the sweep.csv written."""

def sweep_merge(out: str, shards: list[str]) -> str:
    """`vermis sweep-merge`; the path of the merged sweep.csv."""

def optimize(
    scene: str,
    param: list[str],
    objective: str,
    out: str,
    minimize: bool = False,
    require: list[str] = ...,
    budget: int = 200,
    seed: int = 1,
    population: Optional[int] = None,
    model: str = "sim",
    verify: bool = False,
    over: list[str] = ...,
    worst: bool = False,
    restarts: int = 1,
    shard: Optional[str] = None,
    duration: Optional[float] = None,
) -> str:
    """`vermis optimize`; the path of the optimize.csv written."""

def optimize_merge(out: str, shards: list[str]) -> str:
    """`vermis optimize-merge`; the path of the merged optimize.csv."""

def run(scene: Scene) -> dict[str, Any]:
    """report.json's content, with the samples as numpy arrays under
    "trajectory" ({"t": (samples,), "worms": {name: {"x", "v", "lambda",
    "theory_x": (samples, points)}}})."""

class Simulation:
    """A scene stepped from Python. Arrays are (worms, points), head first,
    along the ground (arc length, forward positive)."""

    def __init__(self, scene: Scene) -> None: ...
    def step(self, n: int = 1) -> bool:
        """Steps n times without the GIL; whether the run goes on."""
    @property
    def t(self) -> float: ...
    @property
    def steps(self) -> int: ...
    @property
    def total_steps(self) -> int: ...
    @property
    def dt(self) -> float: ...
    @property
    def running(self) -> bool: ...
    @property
    def positions(self) -> F64:
        """x_i, m, (worms, points)."""
    @property
    def velocities(self) -> F64:
        """ẋ_i, m/s, (worms, points)."""
    @property
    def modes(self) -> npt.NDArray[np.int8]:
        """0 free, 1 resting, 2 sliding (−1 past a worm's points)."""
    @property
    def ground_forces(self) -> F64:
        """The ground's reaction along it, N (spike force λ_i ≥ 0)."""
    @property
    def plane_positions(self) -> F64:
        """Point centres in the plane (x right, y up), (worms, points, 2)."""
    @property
    def theory_positions(self) -> F64: ...
    @property
    def theory_velocities(self) -> F64: ...
    @property
    def link_forces(self) -> F64:
        """μ_j, N, tension positive, (worms, points − 1)."""
    @property
    def action_scale(self) -> F64:
        """Largest |l̇_j| (kinematic) or |u_j| (dynamic) of the scene's drive."""
    @property
    def link_strokes(self) -> F64:
        """[min, max] of each link's length, (worms, points − 1, 2)."""
    @property
    def drive_period(self) -> list[float]: ...
    @property
    def kinematic(self) -> list[bool]: ...
    def set_point_forces(self, forces: F64) -> None:
        """Forces along the ground, N, (worms, points), until set again."""
    def set_link_inputs(self, inputs: F64) -> None:
        """Link input forces u_j, N, (worms, points − 1); dynamic drives."""
    def set_link_rates(self, rates: F64) -> None:
        """Link rates l̇_j, m/s, (worms, points − 1); kinematic drive."""
    def set_brake(self, friction: float) -> None:
        """Forward sliding friction F+ ≥ 0 added to every spike, N, from the next step on."""
    def take_work(self) -> F64:
        """Actuator work since the last call, J, (worms,)."""
    def take_energy(self) -> F64:
        """Actuator energy since the last call, J (∫ Σ |μ_j l̇_j| dt), (worms,)."""
    def gait_rates(self, span: float) -> F64:
        """Rates, m/s, (worms, points − 1), that bring the links to the
        scene's own gait's lengths span s from now (NaN: dynamic drive)."""
    def render(self, width: int = 640, height: int = 360) -> npt.NDArray[np.uint8]:
        """The simulation now as an RGB image, (height, width, 3)."""
    def report(self) -> dict[str, Any]:
        """report.json's content so far."""

class Batch:
    """n one-worm simulations stepped in parallel in Rust."""

    def __init__(self, scenes: Sequence[Scene]) -> None: ...
    def __len__(self) -> int: ...
    def reset(self, e: int, scene: Scene) -> None: ...
    def step(self, actions: F64, kind: str, k: int = 1, skip: Optional[Sequence[bool]] = None) -> None: ...
    @property
    def positions(self) -> F64: ...
    @property
    def velocities(self) -> F64: ...
    @property
    def modes(self) -> npt.NDArray[np.int8]: ...
    @property
    def t(self) -> F64: ...
    @property
    def running(self) -> npt.NDArray[np.bool_]: ...
    @property
    def errors(self) -> list[Optional[str]]: ...
    def take_work(self) -> F64: ...
    def take_energy(self) -> F64: ...
    def render(self, e: int, width: int = 640, height: int = 360) -> npt.NDArray[np.uint8]: ...
