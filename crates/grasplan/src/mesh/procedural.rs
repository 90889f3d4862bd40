//! Meshes made from formulas: test shapes with known geometry and the bundled examples
//! (`examples/make_meshes.rs` writes them to files). Every function returns a validated,
//! closed, outward-oriented [`TriMesh`] (it goes through [`TriMesh::from_raw`]).

use std::collections::HashMap;
use std::f64::consts::PI;
use std::path::Path;

use super::{MeshError, TriMesh};
use crate::geometry::{Point3, Vector3};

fn finish(
    name: &str,
    vertices: Vec<Point3>,
    triangles: Vec<[u32; 3]>,
) -> Result<TriMesh, MeshError> {
    TriMesh::from_raw(Path::new(name), vertices, triangles).map(|(m, _)| m)
}

/// The axis-aligned box |x| ≤ h.x, |y| ≤ h.y, |z| ≤ h.z: 8 vertices, 12 triangles.
pub fn cuboid(h: Vector3) -> Result<TriMesh, MeshError> {
    let v: Vec<Point3> = (0..8)
        .map(|i| {
            Point3::new(
                if i & 1 == 0 { -h.x } else { h.x },
                if i & 2 == 0 { -h.y } else { h.y },
                if i & 4 == 0 { -h.z } else { h.z },
            )
        })
        .collect();
    let quads = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];
    let t = quads
        .iter()
        .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
        .collect();
    finish("box", v, t)
}

/// The icosphere of radius `r`: an icosahedron with each triangle split into 4,
/// `subdivisions` times, every vertex projected onto the sphere (so the mesh lies inside the
/// ball). 20·4ⁿ triangles.
pub fn icosphere(r: f64, subdivisions: u32) -> Result<TriMesh, MeshError> {
    let g = (1.0 + 5f64.sqrt()) / 2.0;
    let mut v: Vec<Vector3> = [
        [-1.0, g, 0.0],
        [1.0, g, 0.0],
        [-1.0, -g, 0.0],
        [1.0, -g, 0.0],
        [0.0, -1.0, g],
        [0.0, 1.0, g],
        [0.0, -1.0, -g],
        [0.0, 1.0, -g],
        [g, 0.0, -1.0],
        [g, 0.0, 1.0],
        [-g, 0.0, -1.0],
        [-g, 0.0, 1.0],
    ]
    .iter()
    .map(|p| Vector3::new(p[0], p[1], p[2]).normalize())
    .collect();
    let mut t: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..subdivisions {
        let mut mid: HashMap<(u32, u32), u32> = HashMap::new();
        let mut next = Vec::with_capacity(t.len() * 4);
        let mut midpoint = |a: u32, b: u32, v: &mut Vec<Vector3>| {
            *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                v.push(((v[a as usize] + v[b as usize]) / 2.0).normalize());
                (v.len() - 1) as u32
            })
        };
        for [a, b, c] in t {
            let ab = midpoint(a, b, &mut v);
            let bc = midpoint(b, c, &mut v);
            let ca = midpoint(c, a, &mut v);
            next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        t = next;
    }
    finish(
        "icosphere",
        v.iter().map(|p| Point3::from(p * r)).collect(),
        t,
    )
}

/// A prism of height `height` (z from 0) over the L-shaped polygon
/// (0,0)–(a,0)–(a,b)–(b,b)–(b,a)–(0,a), 0 < b < a: a box a × a with a square (a−b)² cut
/// out of a corner. Volume (a² − (a−b)²)·height.
pub fn l_block(a: f64, b: f64, height: f64) -> Result<TriMesh, MeshError> {
    let poly = [(0.0, 0.0), (a, 0.0), (a, b), (b, b), (b, a), (0.0, a)];
    let mut v = Vec::new();
    for z in [0.0, height] {
        for &(x, y) in &poly {
            v.push(Point3::new(x, y, z));
        }
    }
    // The caps: the L split at the reflex corner 3 into two convex quads (0,1,2,3), (0,3,4,5).
    let mut t = vec![
        [0, 2, 1],
        [0, 3, 2],
        [0, 4, 3],
        [0, 5, 4],
        [6, 7, 8],
        [6, 8, 9],
        [6, 9, 10],
        [6, 10, 11],
    ];
    for i in 0..6u32 {
        let j = (i + 1) % 6;
        t.push([i, j, j + 6]);
        t.push([i, j + 6, i + 6]);
    }
    finish("l_block", v, t)
}

/// The torus of major radius `major` about z and tube radius `minor`, `nu` segments around
/// z and `nv` around the tube.
pub fn torus(major: f64, minor: f64, nu: u32, nv: u32) -> Result<TriMesh, MeshError> {
    let mut v = Vec::new();
    for i in 0..nu {
        let u = 2.0 * PI * i as f64 / nu as f64;
        for j in 0..nv {
            let w = 2.0 * PI * j as f64 / nv as f64;
            let r = major + minor * w.cos();
            v.push(Point3::new(r * u.cos(), r * u.sin(), minor * w.sin()));
        }
    }
    let id = |i: u32, j: u32| (i % nu) * nv + (j % nv);
    let mut t = Vec::new();
    for i in 0..nu {
        for j in 0..nv {
            t.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            t.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    finish("torus", v, t)
}

/// The dimensions of [`mug`] (lengths in one unit, mm for the bundled example).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MugDimensions {
    /// Outer radius of the cup.
    pub outer_radius: f64,
    /// Wall thickness.
    pub wall: f64,
    /// Height of the cup (the rim at z = height, the outer bottom at z = 0).
    pub height: f64,
    /// Thickness of the bottom.
    pub bottom: f64,
    /// Segments around the axis (a multiple of 4, ≥ 16).
    pub segments: u32,
    /// Rows of the outer wall between z = 0 and z = height (even, ≥ 12).
    pub rows: u32,
    /// Radius of the handle's tube in its middle.
    pub handle_radius: f64,
}

impl Default for MugDimensions {
    /// The bundled mug, sized for the paper's hand: outer radius 25, height 55, wall 4,
    /// bottom 5, handle tube radius 5 (mm).
    fn default() -> Self {
        MugDimensions {
            outer_radius: 25.0,
            wall: 4.0,
            height: 55.0,
            bottom: 5.0,
            segments: 48,
            rows: 22,
            handle_radius: 5.0,
        }
    }
}

/// A mug: a thick-walled cup (a surface of revolution about z: outer bottom, outer wall,
/// rim, inner wall, inner bottom) with a handle on the +x side, a tube swept along a half
/// circle in the x–z plane whose ends are stitched into two openings of the outer wall (3
/// segments wide, 4 rows tall), so the mesh is one closed manifold surface of genus 1. The
/// tube's section is the opening's outline at its ends and blends to a circle of
/// `handle_radius` in its middle.
pub fn mug(d: &MugDimensions) -> Result<TriMesh, MeshError> {
    let n = d.segments as usize;
    let rows = d.rows as usize;
    let (r_out, r_in) = (d.outer_radius, d.outer_radius - d.wall);
    let dz = d.height / rows as f64;
    let dtheta = 2.0 * PI / n as f64;
    // Angles are shifted so that segments 0, 1, 2 span [−1.5, 1.5]·dθ about the +x axis.
    let theta = |k: usize| (k as f64 - 1.5) * dtheta;
    // The profile, from the axis at the outer bottom round to the axis at the inner bottom.
    let mut profile: Vec<(f64, f64)> = Vec::new();
    let disc_rings = 4;
    for i in 1..disc_rings {
        profile.push((r_out * i as f64 / disc_rings as f64, 0.0));
    }
    let wall_start = profile.len();
    for j in 0..=rows {
        profile.push((r_out, j as f64 * dz));
    }
    let inner_rows = ((d.height - d.bottom) / dz).round().max(2.0) as usize;
    for j in 0..=inner_rows {
        let z = d.height - (d.height - d.bottom) * j as f64 / inner_rows as f64;
        profile.push((r_in, z));
    }
    for i in (1..disc_rings).rev() {
        profile.push((r_in * i as f64 / disc_rings as f64, d.bottom));
    }
    let mut v: Vec<Point3> = Vec::new();
    let ring = |p: usize, k: usize| (p * n + (k % n)) as u32;
    for &(r, z) in &profile {
        for k in 0..n {
            let th = theta(k);
            v.push(Point3::new(r * th.cos(), r * th.sin(), z));
        }
    }
    let pole_out = v.len() as u32;
    v.push(Point3::new(0.0, 0.0, 0.0));
    let pole_in = v.len() as u32;
    v.push(Point3::new(0.0, 0.0, d.bottom));
    // The wall openings: segments 0..3, rows [top_row, top_row + 4) and the mirror image.
    let half = rows / 2;
    let top_row = half + 4;
    let bottom_row = rows - top_row - 4;
    let opening = |p: usize, k: usize| {
        let j = p.wrapping_sub(wall_start);
        k < 3 && ((top_row..top_row + 4).contains(&j) || (bottom_row..bottom_row + 4).contains(&j))
    };
    let mut t: Vec<[u32; 3]> = Vec::new();
    for p in 0..profile.len() - 1 {
        for k in 0..n {
            if opening(p, k) {
                continue;
            }
            let (a, b, c, e) = (
                ring(p, k),
                ring(p, k + 1),
                ring(p + 1, k + 1),
                ring(p + 1, k),
            );
            t.push([a, b, c]);
            t.push([a, c, e]);
        }
    }
    let last = profile.len() - 1;
    for k in 0..n {
        t.push([pole_out, ring(0, k + 1), ring(0, k)]);
        t.push([pole_in, ring(last, k), ring(last, k + 1)]);
    }
    // The outline of an opening, as (segment, row) vertex pairs, counter-clockwise in (k, j).
    let outline = |j0: usize| {
        let mut o = Vec::new();
        for k in 0..3 {
            o.push((k, j0));
        }
        for j in 0..4 {
            o.push((3, j0 + j));
        }
        for k in (1..=3).rev() {
            o.push((k, j0 + 4));
        }
        for j in (1..=4).rev() {
            o.push((0, j0 + j));
        }
        o
    };
    let top = outline(top_row);
    let z_top_c = (top_row as f64 + 2.0) * dz;
    let z_bot_c = (bottom_row as f64 + 2.0) * dz;
    let zc = 0.5 * (z_top_c + z_bot_c);
    let arc = 0.5 * (z_top_c - z_bot_c);
    // Section coordinates at the top end: along N(0) = +z, B = +y, T(0) = +x.
    let section: Vec<(f64, f64, f64)> = top
        .iter()
        .map(|&(k, j)| {
            let th = theta(k);
            (
                j as f64 * dz - z_top_c,
                r_out * th.sin(),
                r_out * th.cos() - r_out,
            )
        })
        .collect();
    let wall_vertex = |k: usize, j: usize| ring(wall_start + j, k);
    let m = section.len();
    let steps = 24;
    let mut rings: Vec<Vec<u32>> = Vec::new();
    rings.push(top.iter().map(|&(k, j)| wall_vertex(k, j)).collect());
    for s in 1..steps {
        let phi = PI * s as f64 / steps as f64;
        let c = Vector3::new(r_out + arc * phi.sin(), 0.0, zc + arc * phi.cos());
        let nrm = Vector3::new(phi.sin(), 0.0, phi.cos());
        let tan = Vector3::new(phi.cos(), 0.0, -phi.sin());
        let blend = phi.sin().powi(2);
        let mut r = Vec::with_capacity(m);
        for &(sn, sb, st) in &section {
            let len = (sn * sn + sb * sb).sqrt();
            let (cn, cb) = (sn / len * d.handle_radius, sb / len * d.handle_radius);
            let qn = (1.0 - blend) * sn + blend * cn;
            let qb = (1.0 - blend) * sb + blend * cb;
            let p = c + nrm * qn + Vector3::y() * qb + tan * (st * phi.cos());
            v.push(Point3::from(p));
            r.push((v.len() - 1) as u32);
        }
        rings.push(r);
    }
    // The bottom end: vertex i of the outline mirrored about z = zc.
    let j_mirror = |j: usize| (2.0 * zc / dz).round() as usize - j;
    rings.push(
        top.iter()
            .map(|&(k, j)| wall_vertex(k, j_mirror(j)))
            .collect(),
    );
    for s in 0..steps {
        for i in 0..m {
            let i1 = (i + 1) % m;
            let (a, b, c, e) = (rings[s][i], rings[s][i1], rings[s + 1][i1], rings[s + 1][i]);
            t.push([a, b, c]);
            t.push([a, c, e]);
        }
    }
    finish("mug", v, t)
}
