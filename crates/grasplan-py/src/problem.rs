//! `grasplan.Problem`: a planning problem (`grasplan::problem::Problem`) from a scene file,
//! or a scene template with a mesh from numpy, changed in code (a hand from a URDF, tasks
//! from arrays, explicit hand poses) and planned.

use crate::arrays::{float_vector, rigid_transforms};
use crate::errors::{argument_error, file_error};
use crate::mesh::Mesh;
use crate::plan::{run_plan, threads_of, warn_all, Plan};
use crate::quality::task_from_arrays;
use grasplan::files::hand::load_any_hand;
use grasplan::files::scene::{load_scene, load_scene_with_trimesh, SceneOverrides};
use grasplan::hand::placement::{Grid, Patch, PlacementSet};
use pyo3::prelude::*;
use std::path::PathBuf;
use std::sync::Arc;

/// What stands for a mesh given as arrays in messages and reports.
const ARRAYS: &str = "<arrays>";

/// A planning problem: the object, the hand, the placements, the contact model and the
/// tasks. Made by :meth:`from_scene` or :meth:`from_mesh`; each ``with_*`` method returns
/// a changed copy (a problem is immutable). Every length is in the problem's
/// ``length_unit``, every angle in radians, forces in N.
#[pyclass(frozen, module = "grasplan")]
#[derive(Clone)]
pub struct Problem {
    problem: grasplan::problem::Problem,
    /// The scene file it was read from, while unchanged (the report's `scene_file`).
    scene_file: Option<PathBuf>,
}

impl Problem {
    fn changed(&self, problem: grasplan::problem::Problem) -> Problem {
        Problem {
            problem,
            scene_file: None,
        }
    }
}

#[pymethods]
impl Problem {
    /// The problem of a scene file (``grasplan-scene/1``, with everything it names).
    /// Its warnings are issued as ``UserWarning``.
    #[staticmethod]
    fn from_scene(py: Python<'_>, path: PathBuf) -> PyResult<Problem> {
        let scene = py
            .detach(|| load_scene(&path, &SceneOverrides::default()))
            .map_err(|e| file_error(py, &e))?;
        warn_all(py, &scene.problem.warnings)?;
        Ok(Problem {
            problem: scene.problem,
            scene_file: Some(scene.path),
        })
    }

    /// The scene ``template`` with ``mesh`` (coordinates × ``scale`` in the template's length
    /// unit) as its object, named ``name``: as ``grasplan batch`` plans a mesh item. The
    /// mesh is decomposed into convex parts with the default settings (no cache), and the
    /// template's tasks are computed for it (a motion task's mass and inertia from its
    /// volume).
    #[staticmethod]
    #[pyo3(signature = (template, mesh, *, name = "mesh", scale = 1.0))]
    fn from_mesh(
        py: Python<'_>,
        template: PathBuf,
        mesh: &Mesh,
        name: &str,
        scale: f64,
    ) -> PyResult<Problem> {
        if !(scale.is_finite() && scale > 0.0) {
            return Err(argument_error(
                py,
                "scale",
                format!("must be finite and > 0, got {scale}"),
            ));
        }
        let memory = Arc::new((mesh.mesh.clone(), mesh.notes));
        let scene = py
            .detach(|| {
                load_scene_with_trimesh(
                    &template,
                    name,
                    ARRAYS,
                    memory,
                    scale,
                    &SceneOverrides::default(),
                )
            })
            .map_err(|e| file_error(py, &e))?;
        warn_all(py, &scene.problem.warnings)?;
        Ok(Problem {
            problem: scene.problem,
            scene_file: Some(scene.path),
        })
    }

    /// With the hand of ``path``: a grasplan hand file, or a URDF with its hand manifest
    /// (``NAME.grasplan.toml`` beside it), told apart by content, in the problem's length
    /// unit.
    fn with_hand(&self, py: Python<'_>, path: PathBuf) -> PyResult<Problem> {
        let unit = self.problem.length_unit;
        let (hand, warnings) = py
            .detach(|| load_any_hand(&path, unit))
            .map_err(|e| file_error(py, &e))?;
        warn_all(py, &warnings)?;
        let mut problem = self.problem.clone();
        problem.hand = hand;
        Ok(self.changed(problem))
    }

    /// With one more task named ``name``: the wrenches (K, 6) [f_x, f_y, f_z, m_x, m_y,
    /// m_z] (N, N·length unit), a trajectory with the sample ``times`` (K,) in s, or
    /// without them a polytope of those vertices.
    #[pyo3(signature = (name, wrenches, *, times = None))]
    fn with_task(
        &self,
        py: Python<'_>,
        name: &str,
        wrenches: &Bound<'_, PyAny>,
        times: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Problem> {
        if self.problem.task(name).is_some() {
            return Err(argument_error(
                py,
                "name",
                format!("the problem has a task `{name}` already"),
            ));
        }
        let task = task_from_arrays(py, name, wrenches, times)?;
        Ok(self.changed(self.problem.clone().with_task(task)))
    }

    /// Without tasks (add them with :meth:`with_task`).
    fn without_tasks(&self) -> Problem {
        let mut problem = self.problem.clone();
        problem.tasks.clear();
        self.changed(problem)
    }

    /// With one more placement set named ``name``: explicit hand poses ``poses`` (n, 4, 4),
    /// each the homogeneous transform object_from_hand (the hand frame in the object frame,
    /// the length unit), each rolled about the palm normal by every ``theta`` (radians;
    /// default [0]). Each pose must put the hand's palm point on the object's surface (the
    /// plan raises :class:`InputError` naming the pose otherwise).
    #[pyo3(signature = (name, poses, *, theta = None))]
    fn with_poses(
        &self,
        py: Python<'_>,
        name: &str,
        poses: &Bound<'_, PyAny>,
        theta: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Problem> {
        let poses = rigid_transforms(py, poses, "poses")?;
        let theta = match theta {
            Some(t) if !t.is_none() => {
                let n = t.len().map_err(|_| {
                    argument_error(py, "theta", "must be a sequence of angles (radians)")
                })?;
                let values = float_vector(py, t, "theta", n)?;
                if values.is_empty() {
                    return Err(argument_error(py, "theta", "needs at least one angle"));
                }
                values
            }
            _ => vec![0.0],
        };
        if self.problem.placement_sets.iter().any(|s| s.name == name) {
            return Err(argument_error(
                py,
                "name",
                format!("the problem has a placement set `{name}` already"),
            ));
        }
        let set = PlacementSet {
            name: name.to_string(),
            patch: Patch::Poses { poses, first: 0 },
            theta: Grid::Values(theta),
        };
        Ok(self.changed(self.problem.clone().with_placements(set)))
    }

    /// Without placement sets (add poses with :meth:`with_poses`).
    fn without_placements(&self) -> Problem {
        let mut problem = self.problem.clone();
        problem.placement_sets.clear();
        self.changed(problem)
    }

    /// Raises :class:`InputError` naming the field if the problem cannot be planned (no
    /// placements, no tasks, two tasks of one name, settings out of range).
    fn validate(&self, py: Python<'_>) -> PyResult<()> {
        self.problem
            .validate()
            .map_err(|e| argument_error(py, &e.field, &e.reason))
    }

    /// Plans the problem (see :func:`plan_scene` for ``threads``, ``all_q`` and
    /// ``progress``; the GIL is released and Ctrl-C stops it).
    #[pyo3(signature = (*, threads = None, all_q = false, progress = None))]
    fn plan(
        &self,
        py: Python<'_>,
        threads: Option<i64>,
        all_q: bool,
        progress: Option<Bound<'_, PyAny>>,
    ) -> PyResult<Plan> {
        let threads = threads_of(py, threads)?;
        self.validate(py)?;
        run_plan(
            py,
            &self.problem,
            self.scene_file.as_deref(),
            threads,
            all_q,
            progress.as_ref(),
        )
    }

    /// The problem's name (the report's ``scene``).
    #[getter]
    fn name(&self) -> &str {
        &self.problem.name
    }

    /// ``"mm"`` or ``"m"``: the unit of every length.
    #[getter]
    fn length_unit(&self) -> &'static str {
        self.problem.length_unit.symbol()
    }

    /// The tasks' names.
    #[getter]
    fn task_names(&self) -> Vec<String> {
        self.problem
            .tasks
            .iter()
            .map(|t| t.name().to_string())
            .collect()
    }

    /// The placement sets' names.
    #[getter]
    fn placement_sets(&self) -> Vec<String> {
        self.problem
            .placement_sets
            .iter()
            .map(|s| s.name.clone())
            .collect()
    }

    /// The hand's fingers' names.
    #[getter]
    fn fingers(&self) -> Vec<String> {
        self.problem
            .hand
            .fingers()
            .iter()
            .map(|f| f.name().to_string())
            .collect()
    }

    /// The number of convex parts of the object.
    #[getter]
    fn part_count(&self) -> usize {
        self.problem.object.parts().len()
    }

    /// The hand's palm point (3,), hand frame: where a pose puts the palm on the surface.
    #[getter]
    fn palm_point(&self) -> [f64; 3] {
        self.problem.hand.palm().point.coords.into()
    }

    fn __repr__(&self) -> String {
        format!(
            "Problem(name={:?}, parts={}, fingers={}, placement_sets={}, tasks={:?})",
            self.problem.name,
            self.problem.object.parts().len(),
            self.problem.hand.fingers().len(),
            self.problem.placement_sets.len(),
            self.task_names()
        )
    }
}
