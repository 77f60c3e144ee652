"""Kinestatic grasp synthesis: load a problem, solve it, inspect, write and draw the grasps."""

from os import PathLike
from pathlib import Path
from typing import Any, Callable, Literal, Optional, Union

import numpy as np
import numpy.typing as npt

__version__: str

_Path = Union[str, PathLike[str]]
_Vector = npt.NDArray[np.float64]

class Problem:
    """A grasp synthesis problem: hand, object, contacts, solver."""

    @property
    def name(self) -> str: ...
    @property
    def hand(self) -> str:
        """The hand's name."""
    @property
    def dofs(self) -> int: ...
    @property
    def dof_names(self) -> list[str]:
        """The independent joints' names, in the order of q_t, q_g and q_r."""
    @property
    def contacts(self) -> int: ...
    @property
    def starts(self) -> int: ...
    @property
    def seed(self) -> int: ...
    @property
    def source_path(self) -> str: ...
    def to_json(self) -> str:
        """The problem file's JSON text."""

class Solution:
    """One grasp: configurations, palm pose, contacts, forces."""

    @property
    def feasible(self) -> bool: ...
    @property
    def energy(self) -> float: ...
    @property
    def max_violation(self) -> float: ...
    @property
    def q_t(self) -> _Vector:
        """Touching configuration (rad or length), dof order."""
    @property
    def q_g(self) -> _Vector:
        """Grasping configuration, dof order."""
    @property
    def q_r(self) -> _Vector:
        """Reference configuration (the commanded one), dof order."""
    @property
    def z(self) -> _Vector:
        """Synergy coordinates (q_r = mean + S z) when the problem uses synergies, else empty."""
    @property
    def torques(self) -> _Vector: ...
    @property
    def palm_pose(self) -> npt.NDArray[np.float64]:
        """4x4 homogeneous palm pose in the object frame."""
    @property
    def contact_fingers(self) -> list[int]: ...
    @property
    def contact_points(self) -> npt.NDArray[np.float64]:
        """(n, 3) contact points on the object, object frame."""
    @property
    def contact_normals(self) -> npt.NDArray[np.float64]:
        """(n, 3) outward object normals at the contacts."""
    @property
    def forces(self) -> npt.NDArray[np.float64]:
        """(n, 3) finger forces on the object."""
    @property
    def moments(self) -> npt.NDArray[np.float64]:
        """(n, 3) contact moments (soft fingers), about the grasping points."""
    @property
    def clearance(self) -> float: ...
    @property
    def clearance_grasping(self) -> float: ...
    @property
    def clearance_finger_finger(self) -> float: ...
    @property
    def clearance_finger_palm(self) -> float: ...
    @property
    def stop_reason(self) -> str: ...
    @property
    def start_index(self) -> int: ...
    @property
    def symmetric_copy_of(self) -> Optional[int]:
        """Index in the same result of the grasp this one equals turned by a symmetry of the
        object and load; None when it is no copy."""
    @property
    def quality(self) -> dict[str, Any]:
        """Grasp quality measures (epsilon, volume, force closure, stiffness)."""

class Result:
    """What a solve found (or a solution file holds)."""

    @property
    def problem(self) -> Problem: ...
    @property
    def solutions(self) -> list[Solution]:
        """Feasible grasps, best first."""
    @property
    def best_infeasible(self) -> Optional[Solution]: ...
    @property
    def stats(self) -> dict[str, Any]:
        """The search statistics, as the solution file's "stats" object."""
    @property
    def diagnosis(self) -> str: ...
    def __len__(self) -> int: ...

def load_problem(path: _Path) -> Problem:
    """Reads a problem file (docs/problem-format.md). Raises RuntimeError naming the file and
    the field."""

def problem_from_dict(document: dict[str, Any], base_dir: _Path = ".") -> Problem:
    """Builds a problem from a dict in the problem file's format; relative paths are looked
    up from base_dir, then the data folders."""

def hands() -> list[dict[str, Any]]:
    """Every usable hand: compiled plugins and data-only hands, as dicts."""

def data_dirs() -> list[Path]:
    """The folders hands, objects and problems are looked up in."""

def solve(
    problem: Problem,
    *,
    starts: Optional[int] = None,
    threads: Optional[int] = None,
    seed: Optional[int] = None,
    max_seconds: Optional[float] = None,
    progress: Optional[Callable[[dict[str, Any]], None]] = None,
    diagnose: bool = True,
) -> Result:
    """Multi-start grasp synthesis. starts/threads/seed/max_seconds override the problem's
    solver settings; progress(dict) is called on this thread as starts finish. Runs without
    the GIL; Ctrl-C cancels the search and raises KeyboardInterrupt."""

def write_solution(
    path: _Path, result: Result, rank_by: str = "energy", max_solutions: Optional[int] = None
) -> None:
    """Writes a solution file (the format prehensile-cli solve --out writes), atomically.
    max_solutions keeps only the best that many (by energy) before ranking."""

def read_solution(path: _Path) -> Result:
    """Reads a solution file back into a Result."""

def render(
    solution: Solution,
    *,
    size: tuple[int, int] = (800, 600),
    view: Literal["front", "side", "top", "iso", "grasp"] = "grasp",
) -> npt.NDArray[np.uint8]:
    """Draws a grasp headless (OSMesa): an (height, width, 4) uint8 RGBA array."""
