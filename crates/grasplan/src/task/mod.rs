//! Tasks: the external wrenches a grasp must resist (paper Section 4.1, eqs. 23 and 24).
//!
//! A task is either
//! - a **trajectory** w_ext(t), given as six formulas in `t` or as a CSV table, sampled at K
//!   times; Q is the maximum of σ_min over the samples (eq. 23); or
//! - a **motion** of the object (its pose over time, gravity, its mass properties), whose
//!   external wrench follows by Newton–Euler ([`motion`]), sampled like a trajectory; or
//! - a **wrench polytope**, given as a box of limits per component (2⁶ vertices) or as
//!   explicit vertices; Q is the maximum of σ_min over the vertices (eq. 24).
//!
//! Components are ordered [f_x, f_y, f_z, m_x, m_y, m_z] in the object frame; forces in N,
//! moments in N·(length unit of the contacts) about the object's origin. The sign is that of
//! an *external* wrench: the contacts must apply −w_ext.
//!
//! # Sampling times
//! A formula trajectory with period T and K samples is sampled at t_k = k·T/K,
//! k = 0, …, K−1 (one period, start included, end excluded: for a periodic task t = T
//! repeats t = 0). The paper only says "500 sampling times" over the 5 s period; the
//! alternative t_k = (k+1)·T/K is examined in the reproduction notes.

mod error;
mod formula;
pub mod motion;

pub use error::TaskError;
pub use formula::FormulaTrajectory;
pub use motion::Motion;

use crate::contact::Wrench;
use std::io::Read;

/// Component names, in order, as used in formulas, CSV headers and errors.
pub const COMPONENTS: [&str; 6] = ["fx", "fy", "fz", "mx", "my", "mz"];

/// Where one sampled wrench comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SampleAt {
    /// A trajectory sample at time t (s).
    Time(f64),
    /// A polytope vertex, by its index in the vertex list.
    Vertex(usize),
}

/// One sampled external wrench w_k.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TaskSample {
    /// The external wrench [f; m].
    pub wrench: Wrench,
    /// Its time or vertex index.
    pub at: SampleAt,
}

/// How a task was given.
#[derive(Debug, Clone)]
pub enum TaskKind {
    /// Six formulas in t, sampled over one period.
    Formulas(FormulaTrajectory),
    /// A table of (t, w) rows.
    Table,
    /// An object's motion, sampled at t_k = k·period/samples like a formula trajectory.
    Motion {
        /// The motion.
        motion: Box<Motion>,
        /// The period T (s).
        period: f64,
    },
    /// A box of limits [lo, hi] per component; vertex v takes hi for component c when bit c
    /// of v is set (bit 0 = f_x, …, bit 5 = m_z), lo otherwise.
    Box {
        /// Lower limits.
        lo: [f64; 6],
        /// Upper limits.
        hi: [f64; 6],
    },
    /// Explicit polytope vertices.
    Vertices,
}

/// A named task with its sampled external wrenches (immutable once built).
#[derive(Debug, Clone)]
pub struct Task {
    name: String,
    kind: TaskKind,
    samples: Vec<TaskSample>,
}

impl Task {
    /// A trajectory from six formulas in `t` (components in [`COMPONENTS`] order), sampled
    /// at t_k = k·`period`/`samples`, k = 0..samples−1. Formulas use ordinary infix syntax
    /// (`0.5*cos(2.4*pi*t) + 10`); `pi`, `PI` and `π` are π.
    ///
    /// # Errors
    /// A parse error or an unknown variable naming the component; `samples` = 0; a period
    /// that is not finite and positive; a non-finite value at some sample.
    pub fn from_formulas(
        name: impl Into<String>,
        formulas: [&str; 6],
        period: f64,
        samples: usize,
    ) -> Result<Task, TaskError> {
        let trajectory = FormulaTrajectory::new(formulas, period, samples)?;
        let samples = (0..samples)
            .map(|k| {
                let t = trajectory.sample_time(k);
                trajectory.wrench_at(t).map(|wrench| TaskSample {
                    wrench,
                    at: SampleAt::Time(t),
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Task {
            name: name.into(),
            kind: TaskKind::Formulas(trajectory),
            samples,
        })
    }

    /// The external wrenches of an object's motion ([`Motion::wrench_at`]) at
    /// t_k = k·`period`/`samples`, k = 0..samples−1 (as [`Task::from_formulas`]).
    ///
    /// # Errors
    /// `samples` = 0; a period that is not finite and positive; a formula that is not finite
    /// at a sample, or a sample time outside a point path's times.
    pub fn from_motion(
        name: impl Into<String>,
        motion: Motion,
        period: f64,
        samples: usize,
    ) -> Result<Task, TaskError> {
        if samples == 0 {
            return Err(TaskError::ZeroSamples);
        }
        if !(period.is_finite() && period > 0.0) {
            return Err(TaskError::BadPeriod(period));
        }
        let samples = (0..samples)
            .map(|k| {
                let t = k as f64 * period / samples as f64;
                motion.wrench_at(t).map(|wrench| TaskSample {
                    wrench,
                    at: SampleAt::Time(t),
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Task {
            name: name.into(),
            kind: TaskKind::Motion {
                motion: Box::new(motion),
                period,
            },
            samples,
        })
    }

    /// A trajectory from a CSV table with the header `t,fx,fy,fz,mx,my,mz` (required, in this
    /// order, surrounding spaces ignored) and one sample per row.
    ///
    /// # Errors
    /// A missing or wrong header, a row with the wrong number of fields, a field that is not
    /// a finite number (with its line and column), or no rows.
    pub fn from_csv_reader<R: Read>(name: impl Into<String>, reader: R) -> Result<Task, TaskError> {
        let mut rdr = csv::ReaderBuilder::new()
            .has_headers(true)
            .trim(csv::Trim::All)
            .flexible(true)
            .from_reader(reader);
        let header = rdr
            .headers()
            .map_err(|e| TaskError::Csv {
                line: 1,
                message: e.to_string(),
            })?
            .clone();
        let expected: Vec<&str> = std::iter::once("t").chain(COMPONENTS).collect();
        let got: Vec<&str> = header.iter().collect();
        if got != expected {
            return Err(TaskError::CsvHeader {
                found: got.join(","),
            });
        }
        let mut samples = Vec::new();
        for record in rdr.records() {
            let record = record.map_err(|e| TaskError::Csv {
                line: e.position().map_or(0, |p| p.line()),
                message: e.to_string(),
            })?;
            let line = record.position().map_or(0, |p| p.line());
            if record.len() != 7 {
                return Err(TaskError::Csv {
                    line,
                    message: format!("expected 7 fields, found {}", record.len()),
                });
            }
            let mut values = [0.0; 7];
            for (c, field) in record.iter().enumerate() {
                let v: f64 = field.parse().map_err(|_| TaskError::Csv {
                    line,
                    message: format!("column `{}`: `{field}` is not a number", expected[c]),
                })?;
                if !v.is_finite() {
                    return Err(TaskError::Csv {
                        line,
                        message: format!("column `{}`: value `{field}` is not finite", expected[c]),
                    });
                }
                values[c] = v;
            }
            samples.push(TaskSample {
                wrench: Wrench::from_column_slice(&values[1..]),
                at: SampleAt::Time(values[0]),
            });
        }
        if samples.is_empty() {
            return Err(TaskError::Empty);
        }
        Ok(Task {
            name: name.into(),
            kind: TaskKind::Table,
            samples,
        })
    }

    /// A trajectory from its samples: (t_k in s, w_k), in the given order (a table's
    /// samples, from arrays: a simulator's wrenches over time).
    ///
    /// # Errors
    /// No samples, or a time or wrench component that is not finite, naming the sample.
    pub fn from_samples(
        name: impl Into<String>,
        samples: Vec<(f64, Wrench)>,
    ) -> Result<Task, TaskError> {
        if samples.is_empty() {
            return Err(TaskError::Empty);
        }
        for (k, (t, w)) in samples.iter().enumerate() {
            if !t.is_finite() {
                return Err(TaskError::NonFinite {
                    component: "t",
                    at: format!("sample {k}"),
                });
            }
            if let Some(c) = w.iter().position(|x| !x.is_finite()) {
                return Err(TaskError::NonFinite {
                    component: COMPONENTS[c],
                    at: format!("sample {k} (t = {t})"),
                });
            }
        }
        Ok(Task {
            name: name.into(),
            kind: TaskKind::Table,
            samples: samples
                .into_iter()
                .map(|(t, wrench)| TaskSample {
                    wrench,
                    at: SampleAt::Time(t),
                })
                .collect(),
        })
    }

    /// [`Task::from_csv_reader`] on a string.
    pub fn from_csv_str(name: impl Into<String>, text: &str) -> Result<Task, TaskError> {
        Task::from_csv_reader(name, text.as_bytes())
    }

    /// The wrench box lo ≤ w ≤ hi with its 2⁶ = 64 vertices, vertex v taking `hi[c]` when
    /// bit c of v is set and `lo[c]` otherwise (vertex 0 = lo, vertex 63 = hi).
    ///
    /// # Errors
    /// A non-finite limit or lo > hi, naming the component.
    pub fn from_box(
        name: impl Into<String>,
        lo: [f64; 6],
        hi: [f64; 6],
    ) -> Result<Task, TaskError> {
        for c in 0..6 {
            if !(lo[c].is_finite() && hi[c].is_finite()) {
                return Err(TaskError::NonFinite {
                    component: COMPONENTS[c],
                    at: "box limit".into(),
                });
            }
            if lo[c] > hi[c] {
                return Err(TaskError::InvertedLimits {
                    component: COMPONENTS[c],
                    lo: lo[c],
                    hi: hi[c],
                });
            }
        }
        let samples = (0..64usize)
            .map(|v| TaskSample {
                wrench: Wrench::from_fn(|c, _| if v >> c & 1 == 1 { hi[c] } else { lo[c] }),
                at: SampleAt::Vertex(v),
            })
            .collect();
        Ok(Task {
            name: name.into(),
            kind: TaskKind::Box { lo, hi },
            samples,
        })
    }

    /// A wrench polytope given by its vertices (any points whose convex hull is the set).
    ///
    /// # Errors
    /// No vertices, or a non-finite component.
    pub fn from_vertices(
        name: impl Into<String>,
        vertices: Vec<Wrench>,
    ) -> Result<Task, TaskError> {
        if vertices.is_empty() {
            return Err(TaskError::Empty);
        }
        for (v, w) in vertices.iter().enumerate() {
            if let Some(c) = w.iter().position(|x| !x.is_finite()) {
                return Err(TaskError::NonFinite {
                    component: COMPONENTS[c],
                    at: format!("vertex {v}"),
                });
            }
        }
        let samples = vertices
            .into_iter()
            .enumerate()
            .map(|(v, wrench)| TaskSample {
                wrench,
                at: SampleAt::Vertex(v),
            })
            .collect();
        Ok(Task {
            name: name.into(),
            kind: TaskKind::Vertices,
            samples,
        })
    }

    /// The task's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// How the task was given.
    pub fn kind(&self) -> &TaskKind {
        &self.kind
    }

    /// The sampled external wrenches w_k with their times or vertex indices, in order.
    pub fn samples(&self) -> &[TaskSample] {
        &self.samples
    }

    /// The same task with every length multiplied by `factor` (moments scale with it), e.g.
    /// 1e-3 to go from N·mm to N·m.
    pub fn scaled_lengths(&self, factor: f64) -> Task {
        self.map_wrenches(|w| {
            let mut w = *w;
            w.fixed_rows_mut::<3>(3).scale_mut(factor);
            w
        })
    }

    /// The same task with every wrench mapped by `f` (e.g. a change of object frame).
    pub fn map_wrenches(&self, f: impl Fn(&Wrench) -> Wrench) -> Task {
        Task {
            name: self.name.clone(),
            kind: self.kind.clone(),
            samples: self
                .samples
                .iter()
                .map(|s| TaskSample {
                    wrench: f(&s.wrench),
                    at: s.at,
                })
                .collect(),
        }
    }
}
