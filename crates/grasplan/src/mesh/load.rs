//! Reading mesh files: STL (binary and ASCII, through `stl_io`) and Wavefront OBJ (through
//! `tobj`; polygons are triangulated, points and lines ignored, materials not read).

use std::io::Cursor;
use std::path::Path;

use super::MeshError;
use crate::geometry::Point3;

/// A mesh file format, known from the file's extension (case-insensitive).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MeshFormat {
    /// STL, binary or ASCII (told apart by the content).
    Stl,
    /// Wavefront OBJ.
    Obj,
}

impl MeshFormat {
    /// The format of `path` from its extension.
    pub fn from_path(path: &Path) -> Result<Self, MeshError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        match ext.as_str() {
            "stl" => Ok(MeshFormat::Stl),
            "obj" => Ok(MeshFormat::Obj),
            _ => Err(MeshError::UnknownFormat {
                path: path.to_path_buf(),
                extension: ext,
            }),
        }
    }
}

/// The vertices and triangles of a mesh file, unvalidated.
pub(super) fn read(
    path: &Path,
    bytes: &[u8],
    format: MeshFormat,
) -> Result<(Vec<Point3>, Vec<[u32; 3]>), MeshError> {
    let err = |message: String| MeshError::Read {
        path: path.to_path_buf(),
        message,
    };
    if bytes.is_empty() {
        return Err(MeshError::Empty {
            path: path.to_path_buf(),
            detail: "the file is empty (0 bytes)".into(),
        });
    }
    match format {
        MeshFormat::Stl => {
            let mut cursor = Cursor::new(bytes);
            let mesh = stl_io::read_stl(&mut cursor).map_err(|e| err(format!("STL: {e}")))?;
            let vertices = mesh
                .vertices
                .iter()
                .map(|v| Point3::new(v[0] as f64, v[1] as f64, v[2] as f64))
                .collect();
            let triangles = mesh
                .faces
                .iter()
                .map(|f| f.vertices.map(|i| i as u32))
                .collect();
            Ok((vertices, triangles))
        }
        MeshFormat::Obj => {
            let text = std::str::from_utf8(bytes)
                .map_err(|e| err(format!("OBJ: not UTF-8 text ({e})")))?;
            let options = tobj::LoadOptions {
                triangulate: true,
                ignore_points: true,
                ignore_lines: true,
                ..Default::default()
            };
            let (models, _materials) =
                tobj::load_obj_buf(&mut Cursor::new(text.as_bytes()), &options, |_| {
                    Err(tobj::LoadError::OpenFileFailed)
                })
                .map_err(|e| err(format!("OBJ: {e}")))?;
            let mut vertices = Vec::new();
            let mut triangles = Vec::new();
            for m in &models {
                let base = vertices.len() as u32;
                for p in m.mesh.positions.chunks_exact(3) {
                    vertices.push(Point3::new(p[0], p[1], p[2]));
                }
                for t in m.mesh.indices.chunks_exact(3) {
                    triangles.push([base + t[0], base + t[1], base + t[2]]);
                }
            }
            Ok((vertices, triangles))
        }
    }
}
