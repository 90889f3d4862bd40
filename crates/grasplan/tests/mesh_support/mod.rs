//! Shared by the mesh tests: writing meshes to files, and an independent inside test.

#![allow(dead_code)] // each test file uses a different subset

use grasplan::geometry::{Point3, Vector3};
use grasplan::mesh::TriMesh;
use std::path::{Path, PathBuf};

/// Writes `mesh` as OBJ to `dir/name`.
pub fn write_obj(dir: &Path, name: &str, mesh: &TriMesh) -> PathBuf {
    let p = dir.join(name);
    let mut f = std::fs::File::create(&p).unwrap();
    mesh.write_obj(&mut f, "test mesh").unwrap();
    p
}

/// Writes `mesh` as binary STL to `dir/name`.
pub fn write_stl(dir: &Path, name: &str, mesh: &TriMesh) -> PathBuf {
    let p = dir.join(name);
    let mut f = std::fs::File::create(&p).unwrap();
    mesh.write_stl_binary(&mut f).unwrap();
    p
}

/// Writes raw OBJ text to `dir/name`.
pub fn write_text(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// OBJ text of vertices and 0-based triangles.
pub fn obj_text(vertices: &[[f64; 3]], triangles: &[[usize; 3]]) -> String {
    let mut s = String::new();
    for v in vertices {
        s += &format!("v {} {} {}\n", v[0], v[1], v[2]);
    }
    for t in triangles {
        s += &format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
    }
    s
}

/// The unit cube's faces as outward quads of [`cube`]'s corners.
pub const CUBE_QUADS: [[usize; 4]; 6] = [
    [0, 2, 3, 1],
    [4, 5, 7, 6],
    [0, 1, 5, 4],
    [2, 6, 7, 3],
    [0, 4, 6, 2],
    [1, 3, 7, 5],
];

/// The unit cube's corners and outward triangles.
pub fn cube() -> (Vec<[f64; 3]>, Vec<[usize; 3]>) {
    let v = (0..8)
        .map(|i| [(i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64])
        .collect();
    let t = CUBE_QUADS
        .iter()
        .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
        .collect();
    (v, t)
}

/// The generalised winding number of `mesh` at `p` (1 inside, 0 outside): the sum of the
/// triangles' signed solid angles over 4π (Van Oosterom–Strackee). Independent of the
/// library's column estimator.
pub fn winding_number(mesh: &TriMesh, p: &Point3) -> f64 {
    let mut total = 0.0;
    for t in &mesh.triangles {
        let [a, b, c] = mesh.corners(t).map(|q| q - p);
        let (la, lb, lc) = (a.norm(), b.norm(), c.norm());
        let num = a.dot(&b.cross(&c));
        let den = la * lb * lc + a.dot(&b) * lc + a.dot(&c) * lb + b.dot(&c) * la;
        total += 2.0 * num.atan2(den);
    }
    total / (4.0 * std::f64::consts::PI)
}

/// Seeded uniform points in the box [lo, hi].
pub fn points_in_box(lo: Point3, hi: Point3, n: usize, seed: u64) -> Vec<Point3> {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let u = Vector3::new(rng.random(), rng.random(), rng.random());
            lo + (hi - lo).component_mul(&u)
        })
        .collect()
}
