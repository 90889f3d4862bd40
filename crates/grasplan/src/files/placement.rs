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
//!
//! [[placements]]
//! name = "around"
//! patch = { kind = "approach", directions = "fibonacci", count = 200 }
//! theta = { start = 0, stop = 120, step = 30 }
//!
//! [[placements]]
//! name = "around on a grid"
//! patch = { kind = "approach", directions = "grid", center = [0, 0, 0],
//!           elevation = { start = -90, stop = 90, step = 30, include_stop = true },
//!           azimuth = { start = 0, stop = 360, step = 30 } }             # angle unit
//! theta = { start = 0, stop = 120, step = 30 }
//!
//! [[placements]]
//! name = "from a dataset"
//! patch = { kind = "poses", poses = [
//!     { xyz = [0, 0, 45], rpy = [180, 0, 0] },                        # object_from_hand
//!     { xyz = [45, 0, 0], rpy = [0, -90, 0] } ] }
//! # theta is optional for poses: θ = 0
//! ```
//!
//! A pose patch's poses are the hand's pose in the object frame at θ = 0 (`xyz` in the length
//! unit, `rpy` fixed-axis roll, pitch, yaw in the angle unit, as an object mesh's `pose`);
//! each must put the palm point on the object's surface (see
//! [`crate::hand::placement::Patch::Poses`]).
//!
//! An approach patch has no `phi` and `psi`: its placements are found by moving the palm
//! along each direction until it touches the object (see
//! [`crate::hand::placement`]); `center` (length unit) defaults to the centre of the
//! object's bounding box.

use super::object::PoseFile;
use super::FileError;
use crate::geometry::{Point3, Vector3};
use crate::hand::placement::{Directions, Grid, Patch, PlacementSet};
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
    /// Approach directions around the object.
    Approach {
        /// `fibonacci` (with `count`) or `grid` (with `elevation` and `azimuth`).
        directions: DirectionsKind,
        /// Number of Fibonacci directions.
        count: Option<i64>,
        /// Elevation grid (angle unit), for `grid`.
        elevation: Option<GridFile>,
        /// Azimuth grid (angle unit), for `grid`.
        azimuth: Option<GridFile>,
        /// Centre of the directions (length unit); default the bounding box's centre.
        center: Option<[f64; 3]>,
    },
    /// Explicit hand poses (`object_from_hand` at θ = 0): `xyz` in the length unit, `rpy`
    /// (fixed-axis roll, pitch, yaw, as URDF) in the angle unit.
    Poses {
        /// The poses.
        poses: Vec<PoseFile>,
    },
}

/// The direction sets of an approach patch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DirectionsKind {
    /// The Fibonacci sphere.
    Fibonacci,
    /// An elevation × azimuth grid.
    Grid,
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
    /// First parameter grid (sphere and disc patches).
    pub phi: Option<GridFile>,
    /// Second parameter grid (sphere and disc patches).
    pub psi: Option<GridFile>,
    /// Roll grid (optional for a pose patch: θ = 0).
    pub theta: Option<GridFile>,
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
        let grid = |g: &Option<GridFile>, name: &str, scale: f64| -> Result<Grid, FileError> {
            match g {
                Some(g) => g.to_grid(path, &field(name), scale),
                None => Err(FileError::field(
                    path,
                    field(name),
                    "missing (sphere and disc patches need `phi` and `psi`)",
                )),
            }
        };
        let patch = match &self.patch {
            PatchFile::Sphere { center, radius } => Patch::Sphere {
                center: Point3::from(v(center, k)),
                radius: radius * k,
                phi: grid(&self.phi, "phi", a)?,
                psi: grid(&self.psi, "psi", a)?,
            },
            PatchFile::Disc {
                center,
                u,
                v: vv,
                o,
                t,
                n,
            } => Patch::Disc {
                center: Point3::from(v(center, k)),
                u: unit(u, "u")?,
                v: unit(vv, "v")?,
                o: unit(o, "o")?,
                t: unit(t, "t")?,
                n: unit(n, "n")?,
                phi: grid(&self.phi, "phi", k)?,
                psi: grid(&self.psi, "psi", a)?,
            },
            PatchFile::Approach {
                directions,
                count,
                elevation,
                azimuth,
                center,
            } => {
                for (given, name) in [(&self.phi, "phi"), (&self.psi, "psi")] {
                    if given.is_some() {
                        return Err(FileError::field(
                            path,
                            field(name),
                            "an approach patch has no `phi` or `psi` (its placements come \
                             from the directions)",
                        ));
                    }
                }
                let directions = match directions {
                    DirectionsKind::Fibonacci => {
                        if elevation.is_some() || azimuth.is_some() {
                            return Err(FileError::field(
                                path,
                                field("patch"),
                                "`elevation` and `azimuth` belong to `directions = \"grid\"`",
                            ));
                        }
                        let count = count.ok_or_else(|| {
                            FileError::field(
                                path,
                                field("patch.count"),
                                "missing (`directions = \"fibonacci\"` needs a count)",
                            )
                        })?;
                        if count < 1 {
                            return Err(FileError::field(
                                path,
                                field("patch.count"),
                                format!("must be at least 1, got {count}"),
                            ));
                        }
                        Directions::Fibonacci {
                            count: usize::try_from(count).unwrap_or(usize::MAX),
                        }
                    }
                    DirectionsKind::Grid => {
                        if count.is_some() {
                            return Err(FileError::field(
                                path,
                                field("patch.count"),
                                "`count` belongs to `directions = \"fibonacci\"`",
                            ));
                        }
                        let g = |x: &Option<GridFile>, name: &str| match x {
                            Some(x) => x.to_grid(path, &field(&format!("patch.{name}")), a),
                            None => Err(FileError::field(
                                path,
                                field(&format!("patch.{name}")),
                                "missing (`directions = \"grid\"` needs `elevation` and \
                                 `azimuth`)",
                            )),
                        };
                        Directions::Grid {
                            elevation: g(elevation, "elevation")?,
                            azimuth: g(azimuth, "azimuth")?,
                        }
                    }
                };
                Patch::Approach {
                    center: center.as_ref().map(|c| Point3::from(v(c, k))),
                    directions,
                }
            }
            PatchFile::Poses { poses } => {
                for (given, name) in [(&self.phi, "phi"), (&self.psi, "psi")] {
                    if given.is_some() {
                        return Err(FileError::field(
                            path,
                            field(name),
                            "a pose patch has no `phi` or `psi` (its placements are its poses)",
                        ));
                    }
                }
                if poses.is_empty() {
                    return Err(FileError::field(
                        path,
                        field("patch.poses"),
                        "a pose patch needs at least one pose",
                    ));
                }
                for (i, p) in poses.iter().enumerate() {
                    if !p.xyz.iter().chain(&p.rpy).all(|c| c.is_finite()) {
                        return Err(FileError::field(
                            path,
                            field(&format!("patch.poses[{i}]")),
                            "must be finite",
                        ));
                    }
                }
                Patch::Poses {
                    poses: poses.iter().map(|p| p.to_isometry(k, a)).collect(),
                    first: 0,
                }
            }
        };
        let theta = match (&self.theta, &self.patch) {
            (Some(g), _) => g.to_grid(path, &field("theta"), a)?,
            (None, PatchFile::Poses { .. }) => Grid::Values(vec![0.0]),
            (None, _) => {
                return Err(FileError::field(
                    path,
                    field("theta"),
                    "missing (every patch but a pose patch needs a roll grid `theta`)",
                ))
            }
        };
        Ok(PlacementSet {
            name: self.name.clone(),
            patch,
            theta,
        })
    }
}

/// The number of values of a grid, 0 when the grid is not valid (its enumeration reports
/// why).
fn grid_len(grid: &Grid) -> usize {
    grid.values("", "").map_or(0, |v| v.len())
}

/// An upper bound of the number of placements of `set`, computed without enumerating them
/// (an approach direction may miss the object and give none): the product of its grids'
/// sizes, saturating.
pub fn placement_count(set: &PlacementSet) -> usize {
    let patch = match &set.patch {
        Patch::Sphere { phi, psi, .. } | Patch::Disc { phi, psi, .. } => {
            grid_len(phi).saturating_mul(grid_len(psi))
        }
        Patch::Approach { directions, .. } => match directions {
            Directions::Fibonacci { count } => *count,
            Directions::Grid { elevation, azimuth } => {
                grid_len(elevation).saturating_mul(grid_len(azimuth))
            }
        },
        Patch::Poses { poses, .. } => poses.len(),
    };
    patch.saturating_mul(grid_len(&set.theta))
}
