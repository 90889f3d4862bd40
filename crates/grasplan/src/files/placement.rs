//! Placement sets in scene files (`[[placements]]`).
//!
//! ```toml
//! [[placements]]
//! name = "sphere S"
//! patch = { kind = "sphere", center = [0, 0, 0], radius = 20 }
//! phi = { start = 0, stop = 90, step = 22.5, include_stop = true }   # angle unit
//! psi = { start = 0, stop = 360, step = 45 }                         # half-open by default
//! theta = { start = 0, stop = 120, step = 15 }
//!
//! [[placements]]
//! name = "upper face of E"
//! patch = { kind = "disc", center = [0, 0, 10], u = [1, 0, 0], v = [0, 1, 0],
//!           o = [0, 1, 0], t = [1, 0, 0], n = [0, 0, -1] }
//! phi = { start = 0, stop = 8, step = 2, include_stop = true }       # length unit (radius)
//! psi = { start = 0, stop = 360, step = 22.5 }
//! theta = { values = [0, 15, 30] }                                    # explicit values
//! ```

use super::FileError;
use crate::geometry::{Point3, Vector3};
use crate::hand::placement::{Grid, Patch, PlacementSet};
use serde::Deserialize;
use std::path::Path;

/// A patch in a file.
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum PatchFile {
    /// A sphere patch; φ is the latitude, ψ the longitude (angles).
    Sphere {
        /// Centre.
        center: [f64; 3],
        /// Radius.
        radius: f64,
    },
    /// A planar disc; φ is the radius (a length), ψ the polar angle about `n` from `u`.
    Disc {
        /// Centre.
        center: [f64; 3],
        /// In-plane axis for ψ = 0.
        u: [f64; 3],
        /// In-plane axis for ψ = 90°.
        v: [f64; 3],
        /// Palm tangent o_p.
        o: [f64; 3],
        /// Palm tangent t_p.
        t: [f64; 3],
        /// Inward normal n_p.
        n: [f64; 3],
    },
}

/// A grid in a file: `{ start, stop, step, include_stop = false }` or `{ values = [...] }`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridFile {
    start: Option<f64>,
    stop: Option<f64>,
    step: Option<f64>,
    #[serde(default)]
    include_stop: bool,
    values: Option<Vec<f64>>,
}

impl GridFile {
    fn to_grid(&self, path: &Path, field: &str, scale: f64) -> Result<Grid, FileError> {
        match (&self.values, self.start, self.stop, self.step) {
            (Some(v), None, None, None) => Ok(Grid::Values(v.iter().map(|x| x * scale).collect())),
            (None, Some(start), Some(stop), Some(step)) => Ok(Grid::Range {
                start: start * scale,
                stop: stop * scale,
                step: step * scale,
                include_stop: self.include_stop,
            }),
            _ => Err(FileError::field(
                path,
                field,
                "give either `values = [...]` or all of `start`, `stop` and `step`",
            )),
        }
    }
}

/// One `[[placements]]` entry.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlacementFile {
    /// Name for reports.
    pub name: String,
    /// The patch.
    pub patch: PatchFile,
    /// First parameter grid.
    pub phi: GridFile,
    /// Second parameter grid.
    pub psi: GridFile,
    /// Roll grid.
    pub theta: GridFile,
}

impl PlacementFile {
    /// Converts, lengths scaled by `k`, angles by `a`.
    pub fn to_set(
        &self,
        path: &Path,
        index: usize,
        k: f64,
        a: f64,
    ) -> Result<PlacementSet, FileError> {
        let field = |f: &str| format!("placements[{index}].{f}");
        let v = |x: &[f64; 3], s: f64| Vector3::new(x[0] * s, x[1] * s, x[2] * s);
        let unit = |x: &[f64; 3], name: &str| -> Result<Vector3, FileError> {
            let u = Vector3::from(*x);
            let n = u.norm();
            if !(n.is_finite() && n > 1e-12) {
                return Err(FileError::field(
                    path,
                    field(&format!("patch.{name}")),
                    "must be a finite non-zero vector",
                ));
            }
            Ok(u / n)
        };
        let (patch, phi_scale) = match &self.patch {
            PatchFile::Sphere { center, radius } => (
                Patch::Sphere {
                    center: Point3::from(v(center, k)),
                    radius: radius * k,
                    phi: Grid::Values(vec![]),
                    psi: Grid::Values(vec![]),
                },
                a,
            ),
            PatchFile::Disc {
                center,
                u,
                v: vv,
                o,
                t,
                n,
            } => (
                Patch::Disc {
                    center: Point3::from(v(center, k)),
                    u: unit(u, "u")?,
                    v: unit(vv, "v")?,
                    o: unit(o, "o")?,
                    t: unit(t, "t")?,
                    n: unit(n, "n")?,
                    phi: Grid::Values(vec![]),
                    psi: Grid::Values(vec![]),
                },
                k,
            ),
        };
        let phi_grid = self.phi.to_grid(path, &field("phi"), phi_scale)?;
        let psi_grid = self.psi.to_grid(path, &field("psi"), a)?;
        let patch = match patch {
            Patch::Sphere { center, radius, .. } => Patch::Sphere {
                center,
                radius,
                phi: phi_grid,
                psi: psi_grid,
            },
            Patch::Disc {
                center,
                u,
                v,
                o,
                t,
                n,
                ..
            } => Patch::Disc {
                center,
                u,
                v,
                o,
                t,
                n,
                phi: phi_grid,
                psi: psi_grid,
            },
        };
        Ok(PlacementSet {
            name: self.name.clone(),
            patch,
            theta: self.theta.to_grid(path, &field("theta"), a)?,
        })
    }
}
