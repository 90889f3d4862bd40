"""grasplan: task-oriented optimal grasp planning for real robot hands.

Given an object, a hand and a task (a wrench trajectory in time, or a polytope of wrenches),
grasplan finds every grasp the hand can reach (Algorithm 1 of Zheng & Qian), scores each by
the largest normalised contact force it needs to hold the task (Q; at most 1 holds it within
the force bounds), and returns the globally optimal one (Algorithm 3).

- :class:`Problem` is a planning problem: from a scene file, or a scene template with a
  mesh from numpy as its object; changed in code (:meth:`Problem.with_hand` from a URDF,
  :meth:`Problem.with_task` from arrays, :meth:`Problem.with_poses` for explicit hand poses)
  and planned with :meth:`Problem.plan`.
- :func:`plan_scene` plans a scene file (``grasplan-scene/1``) as ``grasplan plan`` does and
  returns a :class:`Plan` (its :meth:`Plan.report_json` is the CLI's JSON report).
- :func:`evaluate_contacts` gives Q and the σ curve of any contact set (from a simulator,
  another planner) along a wrench trajectory, from numpy arrays.
- :mod:`grasplan.batch` plans a dataset (a batch file, or a folder of meshes in a scene
  template) as Ray tasks, on this machine or a cluster, into the files ``grasplan batch``
  writes (Ray is the optional extra ``grasplan[ray]``).
- :class:`Mesh` is a triangle mesh from numpy arrays (or :meth:`Mesh.from_trimesh`),
  validated as the library validates a mesh file.

Errors are :class:`Error` (the base), :class:`InputError` (bad input, also a ``ValueError``,
with ``file``, ``line`` and ``field``) and :class:`PlanError` (a solver failure).
"""

from grasplan._grasplan import (
    Error,
    Grasp,
    InputError,
    Mesh,
    Optimum,
    Plan,
    PlanError,
    Problem,
    Quality,
    __version__,
    evaluate_contacts,
    plan_scene,
)

__all__ = [
    "Error",
    "Grasp",
    "InputError",
    "Mesh",
    "Optimum",
    "Plan",
    "PlanError",
    "Problem",
    "Quality",
    "__version__",
    "evaluate_contacts",
    "plan_scene",
]
