//! `grasplan.plan_scene`: a scene file planned as `grasplan plan` does, and its `Plan`.

use crate::arrays::{matrix, vector};
use crate::errors::{argument_error, file_error, plan_error, PlanError};
use grasplan::files::scene::{load_scene, SceneOverrides};
use grasplan::plan::report::{report_json, Report};
use grasplan::plan::{grasp_contacts, Observer, Phase, Planner, PlannerSettings};
use grasplan::task::SampleAt;
use numpy::{PyArray1, PyArray2, PyArray3, PyArrayMethods};
use pyo3::exceptions::PyUserWarning;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::num::NonZeroUsize;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::time::Duration;

/// The optimum of one task: the grasp of least Q among the feasible grasps (Algorithm 3).
#[pyclass(frozen, module = "grasplan")]
#[derive(Clone)]
pub struct Optimum {
    /// The task's name.
    #[pyo3(get)]
    task: String,
    /// The optimal grasp's id (index into ``Plan.grasps``).
    #[pyo3(get)]
    grasp: usize,
    /// Its Q = max_k σ_min,k (dimensionless; at most 1 holds the task within the force
    /// bounds).
    #[pyo3(get)]
    q: f64,
    /// The critical sample k̂ (0-based; the lowest k with σ_min,k = Q).
    #[pyo3(get)]
    critical_index: usize,
    /// The critical sample's time (s) for a trajectory, ``None`` for a polytope.
    #[pyo3(get)]
    critical_time: Option<f64>,
}

#[pymethods]
impl Optimum {
    fn __repr__(&self) -> String {
        format!(
            "Optimum(task={:?}, grasp={}, q={}, critical_index={})",
            self.task, self.grasp, self.q, self.critical_index
        )
    }
}

/// One feasible grasp's contacts as the quality criterion uses them: the fingertips, then
/// the palm if it is a contact (object frame, the scene's length unit).
#[pyclass(frozen, module = "grasplan")]
pub struct Grasp {
    /// The grasp's id.
    #[pyo3(get)]
    id: usize,
    /// Who makes each contact: a finger's name, or ``"palm"``.
    #[pyo3(get)]
    contact_names: Vec<String>,
    /// The link that makes each contact (whole-hand closing), ``None`` for the palm and
    /// under the paper's rule (the fingertip).
    #[pyo3(get)]
    contact_links: Vec<Option<String>>,
    positions: Vec<[f64; 3]>,
    normals: Vec<[f64; 3]>,
    tangents: Vec<Option<[[f64; 3]; 2]>>,
    hand_pose: [[f64; 4]; 4],
}

#[pymethods]
impl Grasp {
    /// Contact positions r_i, shape (n, 3).
    #[getter]
    fn positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        matrix(py, &self.positions)
    }

    /// Unit inward normals n_i (pointing into the object), shape (n, 3).
    #[getter]
    fn normals<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        matrix(py, &self.normals)
    }

    /// Explicit tangents (o_i, t_i), shape (n, 2, 3): the palm's printed frame; a row of
    /// NaNs where the scene's tangent basis applies (the fingertips). As
    /// ``evaluate_contacts(tangents=...)`` takes them.
    #[getter]
    fn tangents<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray3<f64>>> {
        let flat: Vec<f64> = self
            .tangents
            .iter()
            .flat_map(|t| t.map_or([f64::NAN; 6], |[o, t]| [o[0], o[1], o[2], t[0], t[1], t[2]]))
            .collect();
        PyArray1::from_vec(py, flat).reshape([self.tangents.len(), 2, 3])
    }

    /// The hand's pose, object_from_hand as a homogeneous transform (4, 4) (object frame,
    /// the length unit): where the hand goes to make the grasp, as
    /// :meth:`Problem.with_poses` takes it.
    #[getter]
    fn hand_pose<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        matrix(py, &self.hand_pose)
    }

    fn __repr__(&self) -> String {
        format!("Grasp(id={}, contacts={})", self.id, self.positions.len())
    }
}

/// One task of a plan: its samples and Algorithm 3's result.
struct TaskData {
    name: String,
    optimum: Option<Optimum>,
    q_by_grasp: Option<Vec<Option<f64>>>,
    times: Vec<Option<f64>>,
    wrenches: Vec<[f64; 6]>,
}

/// The result of :func:`plan_scene`: the feasible grasps, each task's optimum, and the
/// report the CLI writes.
#[pyclass(frozen, module = "grasplan")]
pub struct Plan {
    report: Report,
    all_q: bool,
    tasks: Vec<TaskData>,
    grasps: Vec<Py<Grasp>>,
}

impl Plan {
    fn task(&self, py: Python<'_>, name: &str) -> PyResult<&TaskData> {
        self.tasks.iter().find(|t| t.name == name).ok_or_else(|| {
            let names: Vec<String> = self.tasks.iter().map(|t| format!("{:?}", t.name)).collect();
            argument_error(
                py,
                "task",
                format!(
                    "no task {name:?}; the scene's tasks are {}",
                    names.join(", ")
                ),
            )
        })
    }
}

#[pymethods]
impl Plan {
    /// The JSON report (``grasplan-report/1``), the same text as ``grasplan plan --json``
    /// (with ``--all-q`` if the plan was made with ``all_q``).
    fn report_json(&self) -> PyResult<String> {
        report_json(&self.report, self.all_q).map_err(|e| PlanError::new_err(e.to_string()))
    }

    /// The number of feasible grasps (every placement counted, as the paper counts).
    #[getter]
    fn feasible_count(&self) -> usize {
        self.report.feasible_count
    }

    /// The scene's name.
    #[getter]
    fn scene(&self) -> &str {
        &self.report.scene
    }

    /// The tasks' names, in scene order.
    #[getter]
    fn task_names(&self) -> Vec<String> {
        self.tasks.iter().map(|t| t.name.clone()).collect()
    }

    /// Each task's optimum by name (``None``: no feasible grasp holds the task).
    #[getter]
    fn optima<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for t in &self.tasks {
            d.set_item(&t.name, t.optimum.clone())?;
        }
        Ok(d)
    }

    /// The optimum of ``task`` (``None``: no feasible grasp holds it).
    fn optimum(&self, py: Python<'_>, task: &str) -> PyResult<Option<Optimum>> {
        Ok(self.task(py, task)?.optimum.clone())
    }

    /// Q of every feasible grasp under ``task``, shape (feasible_count,), NaN where a grasp
    /// cannot hold the task. Only for a plan made with ``all_q=True``.
    fn q_by_grasp<'py>(&self, py: Python<'py>, task: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let t = self.task(py, task)?;
        let q = t.q_by_grasp.as_ref().ok_or_else(|| {
            argument_error(
                py,
                "all_q",
                "Q of every grasp needs a plan made with plan_scene(..., all_q=True)",
            )
        })?;
        Ok(vector(
            py,
            q.iter().map(|q| q.unwrap_or(f64::NAN)).collect(),
        ))
    }

    /// The external wrenches w_k of ``task``, shape (K, 6): [f_x, f_y, f_z, m_x, m_y, m_z],
    /// N and N·(length unit), as ``evaluate_contacts`` takes them.
    fn wrenches<'py>(&self, py: Python<'py>, task: &str) -> PyResult<Bound<'py, PyArray2<f64>>> {
        matrix(py, &self.task(py, task)?.wrenches)
    }

    /// The sample times t_k (s) of ``task``, shape (K,); NaN for a polytope's vertices.
    fn sample_times<'py>(
        &self,
        py: Python<'py>,
        task: &str,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let t = self.task(py, task)?;
        Ok(vector(
            py,
            t.times.iter().map(|t| t.unwrap_or(f64::NAN)).collect(),
        ))
    }

    /// The cross table: ``cross[i][j]`` is Q of task ``i``'s optimum under task ``j`` (by
    /// name; ``None`` where it cannot hold task ``j``, or task ``i`` has no optimum), as at the
    /// end of the paper's Section 5.
    #[getter]
    fn cross<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for row in &self.report.cross {
            let r = PyDict::new(py);
            for (task, q) in &row.q {
                r.set_item(task, *q)?;
            }
            d.set_item(&row.optimum_of, r)?;
        }
        Ok(d)
    }

    /// The feasible grasps, by id.
    #[getter]
    fn grasps(&self, py: Python<'_>) -> Vec<Py<Grasp>> {
        self.grasps.iter().map(|g| g.clone_ref(py)).collect()
    }

    /// The settings of the run: ``contact_model``, ``edges``, ``mu``, ``f_max``,
    /// ``tangent_basis``, ``palm_contact``, ``coupling_tolerance``, ``search_order``.
    #[getter]
    fn settings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = &self.report.settings;
        let d = PyDict::new(py);
        d.set_item("contact_model", &s.contact_model)?;
        d.set_item("edges", s.edges)?;
        d.set_item("mu", s.mu)?;
        d.set_item("f_max", s.f_max)?;
        d.set_item("tangent_basis", &s.tangent_basis)?;
        d.set_item("palm_contact", s.palm_contact)?;
        d.set_item("coupling_tolerance", s.coupling_tolerance)?;
        d.set_item("search_order", &s.search_order)?;
        Ok(d)
    }

    /// Wall times of the phases (s): ``feasible``, ``optimum``, ``cross``, ``total``.
    #[getter]
    fn timing<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let t = &self.report.timing;
        let d = PyDict::new(py);
        d.set_item("feasible", t.feasible_s)?;
        d.set_item("optimum", t.optimum_s)?;
        d.set_item("cross", t.cross_s)?;
        d.set_item("total", t.total_s)?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "Plan(scene={:?}, feasible_count={}, tasks={:?})",
            self.report.scene,
            self.report.feasible_count,
            self.tasks
                .iter()
                .map(|t| t.name.as_str())
                .collect::<Vec<_>>()
        )
    }
}

/// What the plan's threads tell the calling thread: whether to stop (set by the caller on
/// a signal or a callback's exception), and the latest progress, which the caller hands
/// to the Python callback.
struct Relay {
    stop: AtomicBool,
    progress: Option<Mutex<Option<(Phase, usize, usize)>>>,
}

impl Observer for Relay {
    fn progress(&self, phase: Phase, done: usize, total: usize) {
        if let Some(p) = &self.progress {
            if let Ok(mut p) = p.lock() {
                *p = Some((phase, done, total));
            }
        }
    }

    fn cancelled(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }
}

/// A phase's name for the progress callback.
fn phase_name(phase: Phase) -> &'static str {
    match phase {
        Phase::Feasible => "feasible",
        Phase::Optimum => "optimum",
        Phase::Refine => "refine",
        Phase::Classical => "classical",
    }
}

/// How often the calling thread checks for Python signals (and reports progress) while a
/// plan runs.
const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// `threads` as the planner takes it (at least 1).
pub fn threads_of(py: Python<'_>, threads: Option<i64>) -> PyResult<Option<NonZeroUsize>> {
    match threads {
        Some(n) if n < 1 => Err(argument_error(
            py,
            "threads",
            format!("must be at least 1, got {n}"),
        )),
        Some(n) => Ok(Some(
            usize::try_from(n)
                .ok()
                .and_then(NonZeroUsize::new)
                .ok_or_else(|| argument_error(py, "threads", format!("{n} is too many")))?,
        )),
        None => Ok(None),
    }
}

/// Issues the problem's warnings as `UserWarning`s.
pub fn warn_all(py: Python<'_>, warnings: &[String]) -> PyResult<()> {
    for w in warnings {
        let text = std::ffi::CString::new(w.replace('\0', " "))?;
        PyErr::warn(py, &py.get_type::<PyUserWarning>(), &text, 1)?;
    }
    Ok(())
}

/// Loads the scene file ``path`` (``grasplan-scene/1``, with everything it names) and plans
/// it as ``grasplan plan`` does: Algorithm 1 (every feasible grasp), then Algorithm 3 for
/// every task (its optimum), and the cross table. The GIL is released while it runs, on a
/// pool of ``threads`` threads (default: every core); the result but for its timing is the
/// same for any number. ``all_q`` also gives Q of every feasible grasp under every task
/// (:meth:`Plan.q_by_grasp`). ``progress(phase, done, total)`` is called on this thread as
/// the plan goes (at most every 50 ms, and at the end): ``phase`` is ``"feasible"``
/// (placements) or ``"optimum"`` (tasks). Ctrl-C (any signal whose handler raises), or an
/// exception raised by ``progress``, stops the plan within a fraction of a second and
/// raises that exception (``KeyboardInterrupt``).
///
/// Raises :class:`InputError` for a bad scene (with ``file``, ``line`` and ``field``), and
/// :class:`PlanError` if a solver fails. The scene's warnings (a repaired mesh, an unusable
/// cache) are issued as ``UserWarning``.
#[pyfunction]
#[pyo3(signature = (path, *, threads = None, all_q = false, progress = None))]
pub fn plan_scene(
    py: Python<'_>,
    path: PathBuf,
    threads: Option<i64>,
    all_q: bool,
    progress: Option<Bound<'_, PyAny>>,
) -> PyResult<Plan> {
    let threads = threads_of(py, threads)?;
    let scene = py
        .detach(|| load_scene(&path, &SceneOverrides::default()))
        .map_err(|e| file_error(py, &e))?;
    warn_all(py, &scene.problem.warnings)?;
    run_plan(
        py,
        &scene.problem,
        Some(&scene.path),
        threads,
        all_q,
        progress.as_ref(),
    )
}

/// Plans `problem` (see [`plan_scene`]): on a thread of its own, while this one, the
/// caller's, waits with the GIL released, checks for signals and reports progress.
pub fn run_plan(
    py: Python<'_>,
    problem: &grasplan::problem::Problem,
    scene_file: Option<&Path>,
    threads: Option<NonZeroUsize>,
    all_q: bool,
    progress: Option<&Bound<'_, PyAny>>,
) -> PyResult<Plan> {
    if let Some(p) = progress {
        if !p.is_callable() {
            return Err(argument_error(
                py,
                "progress",
                "must be callable as progress(phase, done, total)",
            ));
        }
    }
    let planner = Planner::new(PlannerSettings {
        all_q,
        threads,
        ..PlannerSettings::default()
    });
    let relay = Relay {
        stop: AtomicBool::new(false),
        progress: progress.map(|_| Mutex::new(None)),
    };
    // Python runs signal handlers on its main thread only: the plan runs on a thread of
    // its own, and this one wakes every SIGNAL_POLL (or when the plan ends).
    let (result, raised) = std::thread::scope(|scope| {
        let caller = std::thread::current();
        let relay = &relay;
        let planner = &planner;
        let worker = scope.spawn(move || {
            let result = planner.plan_observed(problem, relay);
            caller.unpark();
            result
        });
        let mut raised: Option<PyErr> = None;
        let mut shown = None;
        let mut report = |raised: &mut Option<PyErr>| {
            let (Some(callback), Some(latest)) = (progress, &relay.progress) else {
                return;
            };
            let now = latest.lock().ok().and_then(|p| *p);
            if let Some((phase, done, total)) = now.filter(|n| Some(*n) != shown) {
                shown = Some((phase, done, total));
                if let Err(e) = callback.call1((phase_name(phase), done, total)) {
                    relay.stop.store(true, Ordering::Relaxed);
                    *raised = Some(e);
                }
            }
        };
        while !worker.is_finished() {
            py.detach(|| std::thread::park_timeout(SIGNAL_POLL));
            if raised.is_none() && !worker.is_finished() {
                if let Err(e) = py.check_signals() {
                    relay.stop.store(true, Ordering::Relaxed);
                    raised = Some(e);
                }
            }
            if raised.is_none() {
                report(&mut raised);
            }
        }
        if raised.is_none() {
            report(&mut raised);
        }
        // A panic in the library is a bug; it surfaces as a PlanError, not a crash.
        let result = worker.join().map_err(|_| {
            PlanError::new_err("the planner panicked (a bug: please report it with the problem)")
        });
        (result, raised)
    });
    if let Some(e) = raised {
        return Err(e);
    }
    let plan = result?.map_err(|e| plan_error(py, scene_file, &problem.name, &e))?;
    let result = &plan.result;
    let report = plan.report(problem, scene_file);
    let tasks = result
        .tasks
        .iter()
        .zip(&problem.tasks)
        .map(|(tr, task)| TaskData {
            name: tr.name.clone(),
            optimum: tr.optimum.as_ref().map(|o| Optimum {
                task: tr.name.clone(),
                grasp: o.grasp,
                q: o.q,
                critical_index: o.critical_index,
                critical_time: match task.samples()[o.critical_index].at {
                    SampleAt::Time(t) => Some(t),
                    SampleAt::Vertex(_) => None,
                },
            }),
            q_by_grasp: tr
                .q_by_grasp
                .as_ref()
                .map(|v| v.iter().map(|q| q.value()).collect()),
            times: task
                .samples()
                .iter()
                .map(|s| match s.at {
                    SampleAt::Time(t) => Some(t),
                    SampleAt::Vertex(_) => None,
                })
                .collect(),
            wrenches: task
                .samples()
                .iter()
                .map(|s| std::array::from_fn(|c| s.wrench[c]))
                .collect(),
        })
        .collect();
    let grasps = result
        .search
        .grasps
        .iter()
        .zip(&report.grasps)
        .map(|(g, gr)| {
            let contacts = grasp_contacts(g, &problem.contact).map_err(|e| {
                plan_error(
                    py,
                    scene_file,
                    &problem.name,
                    &grasplan::plan::PlanError::Contact(e),
                )
            })?;
            Py::new(
                py,
                Grasp {
                    id: gr.id,
                    contact_names: gr.contacts.iter().map(|c| c.by.clone()).collect(),
                    contact_links: gr.contacts.iter().map(|c| c.link.clone()).collect(),
                    positions: contacts.iter().map(|c| c.position.coords.into()).collect(),
                    normals: contacts
                        .iter()
                        .map(|c| c.inward_normal.into_inner().into())
                        .collect(),
                    tangents: contacts
                        .iter()
                        .map(|c| c.tangent.map(|(o, t)| [o.into(), t.into()]))
                        .collect(),
                    hand_pose: {
                        let m = g.hand_pose.to_homogeneous();
                        std::array::from_fn(|r| std::array::from_fn(|c| m[(r, c)]))
                    },
                },
            )
        })
        .collect::<PyResult<Vec<_>>>()?;
    Ok(Plan {
        report,
        all_q,
        tasks,
        grasps,
    })
}
