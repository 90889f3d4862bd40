//! `grasplan.Mesh`: a triangle mesh from numpy arrays (or a trimesh mesh), validated by the
//! library's mesh code (`grasplan::mesh::TriMesh::from_raw`) as a mesh file is.

use crate::arrays::{faces, float_rows, matrix};
use crate::errors::{argument_error, mesh_error};
use grasplan::geometry::Point3;
use grasplan::mesh::{decompose, DecompositionSettings, MeshNotes, TriMesh};
use numpy::{PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyType};
use std::path::Path;

/// The name of a mesh given as arrays, in the library's messages.
const ARRAYS: &str = "<arrays>";

/// A triangle mesh, validated as the library validates a mesh file.
///
/// ``vertices`` (V, 3) are real coordinates (the caller's length unit), ``faces`` (F, 3)
/// integer vertex indices. Vertices with identical coordinates are welded, zero-area
/// triangles dropped, triangles oriented consistently and, for a closed mesh, outward
/// (``notes`` says what was repaired). A mesh that does not bound a solid (a hole, an edge
/// of more than two triangles, conflicting orientations) raises :class:`InputError`
/// unless ``allow_open`` is true; so do bad arrays (wrong shape or dtype, NaN or infinite
/// coordinates, an index out of range, no triangles), naming the argument.
#[pyclass(frozen, module = "grasplan")]
pub struct Mesh {
    pub(crate) mesh: TriMesh,
    pub(crate) notes: MeshNotes,
}

impl Mesh {
    fn build(
        py: Python<'_>,
        vertices: &Bound<'_, PyAny>,
        faces_obj: &Bound<'_, PyAny>,
        allow_open: bool,
    ) -> PyResult<Self> {
        let v = float_rows::<3>(py, vertices, "vertices", None)?;
        let f = faces(py, faces_obj, v.len())?;
        let points = v.into_iter().map(Point3::from).collect();
        let (mesh, notes) =
            TriMesh::from_raw(Path::new(ARRAYS), points, f).map_err(|e| mesh_error(py, &e))?;
        if let (false, Some(defects)) = (allow_open, notes.defects()) {
            return Err(argument_error(
                py,
                "faces",
                format!(
                    "the mesh does not bound a solid: {defects} (pass allow_open=True to keep it)"
                ),
            ));
        }
        Ok(Mesh { mesh, notes })
    }
}

#[pymethods]
impl Mesh {
    #[new]
    #[pyo3(signature = (vertices, faces, *, allow_open = false))]
    fn new(
        py: Python<'_>,
        vertices: &Bound<'_, PyAny>,
        faces: &Bound<'_, PyAny>,
        allow_open: bool,
    ) -> PyResult<Self> {
        Mesh::build(py, vertices, faces, allow_open)
    }

    /// The mesh of a ``trimesh.Trimesh`` (its ``vertices`` and ``faces``), validated as
    /// ``Mesh(m.vertices, m.faces)``.
    #[classmethod]
    #[pyo3(signature = (mesh, *, allow_open = false))]
    fn from_trimesh(
        _cls: &Bound<'_, PyType>,
        py: Python<'_>,
        mesh: &Bound<'_, PyAny>,
        allow_open: bool,
    ) -> PyResult<Self> {
        let get = |name: &str| {
            mesh.getattr(name).map_err(|_| {
                argument_error(
                    py,
                    "mesh",
                    format!("has no `{name}`: expected a trimesh.Trimesh"),
                )
            })
        };
        Mesh::build(py, &get("vertices")?, &get("faces")?, allow_open)
    }

    /// The enclosed volume (length unit cubed) by the divergence theorem, or ``None`` for a
    /// mesh that does not bound a solid.
    #[getter]
    fn volume(&self) -> Option<f64> {
        self.notes.is_closed().then(|| self.mesh.volume())
    }

    /// Whether the mesh bounds a solid: closed, manifold and consistently oriented.
    #[getter]
    fn is_closed(&self) -> bool {
        self.notes.is_closed()
    }

    /// The validated vertices, shape (V, 3) (welded: each used by some face).
    #[getter]
    fn vertices<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let rows: Vec<[f64; 3]> = self.mesh.vertices.iter().map(|p| [p.x, p.y, p.z]).collect();
        matrix(py, &rows)
    }

    /// The validated faces, shape (F, 3), int64 indices into ``vertices``, counter-clockwise
    /// seen from outside for a closed mesh.
    #[getter]
    fn faces<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<i64>>> {
        let flat: Vec<i64> = self
            .mesh
            .triangles
            .iter()
            .flatten()
            .map(|&i| i64::from(i))
            .collect();
        numpy::PyArray1::from_vec(py, flat).reshape([self.mesh.triangles.len(), 3])
    }

    /// What validation repaired and found: ``welded_vertices``, ``dropped_degenerate``,
    /// ``flipped_for_consistency``, ``reversed_inward``, ``boundary_edges``,
    /// ``non_manifold_edges``, ``orientation_conflicts``, ``components``.
    #[getter]
    fn notes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let n = &self.notes;
        let d = PyDict::new(py);
        d.set_item("welded_vertices", n.welded_vertices)?;
        d.set_item("dropped_degenerate", n.dropped_degenerate)?;
        d.set_item("flipped_for_consistency", n.flipped_for_consistency)?;
        d.set_item("reversed_inward", n.reversed_inward)?;
        d.set_item("boundary_edges", n.boundary_edges)?;
        d.set_item("non_manifold_edges", n.non_manifold_edges)?;
        d.set_item("orientation_conflicts", n.orientation_conflicts)?;
        d.set_item("components", n.components)?;
        Ok(d)
    }

    /// The convex parts of the mesh as the library decomposes it for planning (one part,
    /// the hull, for a convex mesh; V-HACD with the default settings otherwise): for each
    /// part, the points (m, 3) it is the convex hull of. A mesh with no part of any volume
    /// (a flat sheet) raises :class:`InputError`.
    fn convex_parts<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyArray2<f64>>>> {
        let d = py
            .detach(|| {
                decompose(
                    Path::new(ARRAYS),
                    &self.mesh,
                    &DecompositionSettings::default(),
                )
            })
            .map_err(|e| mesh_error(py, &e))?;
        d.part_points
            .iter()
            .map(|pts| {
                let rows: Vec<[f64; 3]> = pts.iter().map(|p| [p.x, p.y, p.z]).collect();
                matrix(py, &rows)
            })
            .collect()
    }

    fn __repr__(&self) -> String {
        format!(
            "Mesh(vertices={}, faces={}, closed={})",
            self.mesh.vertices.len(),
            self.mesh.triangles.len(),
            if self.notes.is_closed() {
                "True"
            } else {
                "False"
            }
        )
    }
}
