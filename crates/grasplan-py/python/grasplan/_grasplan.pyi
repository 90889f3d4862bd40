"""Type stubs of the extension module ``grasplan._grasplan`` (re-exported by ``grasplan``)."""

import os
from typing import Any, Callable, Dict, List, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

class Error(Exception):
    """The base of every error grasplan raises."""

class InputError(Error, ValueError):
    """Bad input: a file, an array or an argument.

    ``file`` is the file the error is in, ``line`` its 1-based line, ``field`` the field of
    the file or the argument of the call (``None`` where unknown).
    """

    file: Optional[str]
    line: Optional[int]
    field: Optional[str]

class PlanError(Error):
    """A computation that failed on valid input (a solver failure)."""

class Optimum:
    """The optimum of one task: the grasp of least Q among the feasible grasps."""

    @property
    def task(self) -> str:
        """The task's name."""
    @property
    def grasp(self) -> int:
        """The optimal grasp's id (index into ``Plan.grasps``)."""
    @property
    def q(self) -> float:
        """Its Q = max_k σ_min,k (at most 1 holds the task within the force bounds)."""
    @property
    def critical_index(self) -> int:
        """The critical sample k̂ (0-based; the lowest k with σ_min,k = Q)."""
    @property
    def critical_time(self) -> Optional[float]:
        """The critical sample's time (s) for a trajectory, ``None`` for a polytope."""

class Grasp:
    """One feasible grasp's contacts: the fingertips, then the palm if it is a contact."""

    @property
    def id(self) -> int:
        """The grasp's id."""
    @property
    def contact_names(self) -> List[str]:
        """Who makes each contact: a finger's name, or ``"palm"``."""
    @property
    def contact_links(self) -> List[Optional[str]]:
        """The link that makes each contact (whole-hand closing); None for the palm and the paper's rule."""
    @property
    def positions(self) -> npt.NDArray[np.float64]:
        """Contact positions r_i, shape (n, 3), object frame, the scene's length unit."""
    @property
    def normals(self) -> npt.NDArray[np.float64]:
        """Unit inward normals n_i, shape (n, 3)."""
    @property
    def tangents(self) -> npt.NDArray[np.float64]:
        """Explicit tangents (o_i, t_i), shape (n, 2, 3); NaN rows where the scene's basis applies."""
    @property
    def hand_pose(self) -> npt.NDArray[np.float64]:
        """The hand's pose object_from_hand, shape (4, 4), as :meth:`Problem.with_poses` takes it."""

class Plan:
    """The result of :func:`plan_scene`."""

    def report_json(self) -> str:
        """The JSON report, the same text as ``grasplan plan --json`` (``--all-q`` with ``all_q``)."""
    @property
    def feasible_count(self) -> int:
        """The number of feasible grasps (every placement counted)."""
    @property
    def scene(self) -> str:
        """The scene's name."""
    @property
    def task_names(self) -> List[str]:
        """The tasks' names, in scene order."""
    @property
    def optima(self) -> Dict[str, Optional[Optimum]]:
        """Each task's optimum by name (``None``: no feasible grasp holds the task)."""
    def optimum(self, task: str) -> Optional[Optimum]:
        """The optimum of ``task`` (``None``: no feasible grasp holds it)."""
    def q_by_grasp(self, task: str) -> npt.NDArray[np.float64]:
        """Q of every feasible grasp under ``task``, NaN where it cannot hold it (needs ``all_q``)."""
    def wrenches(self, task: str) -> npt.NDArray[np.float64]:
        """The external wrenches w_k of ``task``, shape (K, 6)."""
    def sample_times(self, task: str) -> npt.NDArray[np.float64]:
        """The sample times t_k (s) of ``task``, shape (K,); NaN for a polytope's vertices."""
    @property
    def cross(self) -> Dict[str, Dict[str, Optional[float]]]:
        """Q of each task's optimum (outer key) under every task (inner key)."""
    @property
    def grasps(self) -> List[Grasp]:
        """The feasible grasps, by id."""
    @property
    def settings(self) -> Dict[str, object]:
        """The settings of the run (contact model, edges, μ, f_max, tangent basis, ...)."""
    @property
    def timing(self) -> Dict[str, float]:
        """Wall times of the phases (s): feasible, optimum, cross, total."""

ProgressCallback = Callable[[str, int, int], object]

def plan_scene(
    path: Union[str, "os.PathLike[str]"],
    *,
    threads: Optional[int] = None,
    all_q: bool = False,
    progress: Optional[ProgressCallback] = None,
) -> Plan:
    """Loads a scene file and plans it as ``grasplan plan`` does (the GIL released; Ctrl-C,
    or an exception from ``progress(phase, done, total)``, stops it and raises)."""

class Problem:
    """A planning problem; each ``with_*`` method returns a changed copy."""

    @staticmethod
    def from_scene(path: Union[str, "os.PathLike[str]"]) -> "Problem":
        """The problem of a scene file."""
    @staticmethod
    def from_mesh(
        template: Union[str, "os.PathLike[str]"],
        mesh: "Mesh",
        *,
        name: str = "mesh",
        scale: float = 1.0,
    ) -> "Problem":
        """The scene ``template`` with ``mesh`` (× ``scale``) as its object, as ``grasplan batch`` plans a mesh."""
    def with_hand(self, path: Union[str, "os.PathLike[str]"]) -> "Problem":
        """With the hand of a hand file or a URDF with its manifest."""
    def with_task(
        self,
        name: str,
        wrenches: npt.ArrayLike,
        *,
        times: Optional[npt.ArrayLike] = None,
    ) -> "Problem":
        """With one more task: wrenches (K, 6) over ``times`` (K,), or a polytope's vertices."""
    def without_tasks(self) -> "Problem": ...
    def with_poses(
        self,
        name: str,
        poses: npt.ArrayLike,
        *,
        theta: Optional[npt.ArrayLike] = None,
    ) -> "Problem":
        """With explicit hand poses (n, 4, 4), each object_from_hand, rolled by every ``theta``."""
    def without_placements(self) -> "Problem": ...
    def validate(self) -> None:
        """Raises :class:`InputError` naming the field if the problem cannot be planned."""
    def plan(
        self,
        *,
        threads: Optional[int] = None,
        all_q: bool = False,
        progress: Optional[ProgressCallback] = None,
    ) -> Plan:
        """Plans the problem (as :func:`plan_scene`)."""
    @property
    def name(self) -> str: ...
    @property
    def length_unit(self) -> str:
        """``"mm"`` or ``"m"``."""
    @property
    def task_names(self) -> List[str]: ...
    @property
    def placement_sets(self) -> List[str]: ...
    @property
    def fingers(self) -> List[str]: ...
    @property
    def part_count(self) -> int: ...
    @property
    def palm_point(self) -> List[float]:
        """The palm point, hand frame."""

class Quality:
    """Q of a contact set along a task, with σ_min of every sample."""

    @property
    def holds(self) -> bool:
        """Whether every sample can be equilibrated."""
    @property
    def q(self) -> Optional[float]:
        """Q = max_k σ_min,k, or ``None`` when some sample cannot be equilibrated."""
    @property
    def critical_index(self) -> Optional[int]:
        """The critical sample k̂, or ``None``."""
    @property
    def first_failing_index(self) -> Optional[int]:
        """The first sample that cannot be equilibrated, or ``None``."""
    @property
    def sigmas(self) -> npt.NDArray[np.float64]:
        """σ_min of every sample, shape (K,), NaN where it cannot be equilibrated."""

def evaluate_contacts(
    positions: npt.ArrayLike,
    normals: npt.ArrayLike,
    wrenches: npt.ArrayLike,
    *,
    mu: Union[float, npt.ArrayLike],
    f_max: Union[float, npt.ArrayLike],
    model: str = "linearized",
    edges: Optional[int] = None,
    torsion_coefficient: Optional[float] = None,
    tangent_basis: str = "centroid",
    tangents: Optional[npt.ArrayLike] = None,
    times: Optional[npt.ArrayLike] = None,
) -> Quality:
    """Q of the contacts (n, 3) with inward normals (n, 3) along the wrenches (K, 6)."""

class Mesh:
    """A triangle mesh from arrays, validated as the library validates a mesh file."""

    def __init__(
        self, vertices: npt.ArrayLike, faces: npt.ArrayLike, *, allow_open: bool = False
    ) -> None: ...
    @classmethod
    def from_trimesh(cls, mesh: object, *, allow_open: bool = False) -> "Mesh":
        """The mesh of a ``trimesh.Trimesh`` (its ``vertices`` and ``faces``)."""
    @property
    def volume(self) -> Optional[float]:
        """The enclosed volume, or ``None`` for a mesh that does not bound a solid."""
    @property
    def is_closed(self) -> bool:
        """Whether the mesh bounds a solid."""
    @property
    def vertices(self) -> npt.NDArray[np.float64]:
        """The validated vertices, shape (V, 3)."""
    @property
    def faces(self) -> npt.NDArray[np.int64]:
        """The validated faces, shape (F, 3)."""
    @property
    def notes(self) -> Dict[str, Union[int, bool]]:
        """What validation repaired and found."""
    def convex_parts(self) -> List[npt.NDArray[np.float64]]:
        """The convex parts of the mesh as the library decomposes it for planning (the points
        each part is the hull of); a flat sheet raises :class:`InputError`."""

# The library's batch functions, for ``grasplan.batch`` (private).
_ItemTuple = Tuple[str, Optional[str], Optional[str], Optional[str], float]

def _batch_load(path: str) -> List[_ItemTuple]: ...
def _batch_folder(template: str, meshes: str) -> List[_ItemTuple]: ...
def _batch_plan(item: _ItemTuple, threads: int) -> Tuple[Dict[str, Any], Optional[str]]: ...
def _batch_finished(out: str, name: str) -> Optional[Dict[str, Any]]: ...
def _batch_write_report(out: str, name: str, text: str) -> str: ...
def _batch_write_table(out: str, rows: List[Dict[str, Any]]) -> str: ...
