//! Bad meshes give clear errors naming the file; repaired meshes, meshes that are not closed
//! (counted in their notes) and unit mistakes give warnings.

mod mesh_support;

use grasplan::files::scene::{load_scene, SceneOverrides};
use grasplan::mesh::procedural::cuboid;
use grasplan::mesh::{MeshError, TriMesh};
use mesh_support::*;
use std::path::{Path, PathBuf};

fn load(path: &Path) -> Result<(TriMesh, grasplan::mesh::MeshNotes), MeshError> {
    TriMesh::load(path, 1.0)
}

#[test]
fn corrupt_stl_is_a_read_error_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    // 80-byte header, a count of 1000 triangles, and 10 bytes: truncated binary STL.
    let mut bytes = vec![b'x'; 80];
    bytes.extend_from_slice(&1000u32.to_le_bytes());
    bytes.extend_from_slice(&[0u8; 10]);
    let p = dir.path().join("broken.stl");
    std::fs::write(&p, &bytes).unwrap();
    let e = load(&p).unwrap_err();
    assert!(matches!(e, MeshError::Read { .. }), "{e:?}");
    assert!(e.to_string().contains("broken.stl"), "{e}");
}

#[test]
fn empty_files_and_meshes_without_triangles_are_empty_errors() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["empty.stl", "empty.obj"] {
        let p = write_text(dir.path(), name, "");
        let e = load(&p).unwrap_err();
        assert!(matches!(e, MeshError::Empty { .. }), "{e:?}");
        assert!(
            e.to_string().contains(name) && e.to_string().contains("empty"),
            "{e}"
        );
    }
    let p = write_text(dir.path(), "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
    let e = load(&p).unwrap_err();
    assert!(matches!(e, MeshError::Empty { .. }), "{e:?}");
    assert!(e.to_string().contains("no triangles"), "{e}");
    let p = write_text(
        dir.path(),
        "flat.obj",
        "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n",
    );
    let e = load(&p).unwrap_err();
    assert!(e.to_string().contains("zero area"), "{e}");
}

#[test]
fn unknown_extension_is_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let p = write_text(dir.path(), "mesh.ply", "ply\n");
    let e = load(&p).unwrap_err();
    assert!(matches!(e, MeshError::UnknownFormat { .. }), "{e:?}");
    assert!(e.to_string().contains("mesh.ply") && e.to_string().contains("ply"));
}

#[test]
fn non_finite_coordinate_is_an_error_naming_the_vertex() {
    let dir = tempfile::tempdir().unwrap();
    let (mut v, t) = cube();
    v[5][1] = f64::NAN;
    let p = write_text(dir.path(), "nan.obj", &obj_text(&v, &t));
    let e = load(&p).unwrap_err();
    assert!(matches!(e, MeshError::NonFinite { vertex: 5, .. }), "{e:?}");
}

#[test]
fn open_mesh_loads_with_its_boundary_edges_counted() {
    let dir = tempfile::tempdir().unwrap();
    let (v, mut t) = cube();
    t.pop();
    let p = write_text(dir.path(), "open.obj", &obj_text(&v, &t));
    let (m, notes) = load(&p).unwrap();
    assert_eq!(m.triangles.len(), 11);
    assert_eq!(notes.boundary_edges, 3);
    assert!(!notes.is_closed());
    let what = notes.defects().unwrap();
    assert!(what.contains("not closed: 3 boundary edges"), "{what}");
}

#[test]
fn non_manifold_mesh_loads_with_its_non_manifold_edge_counted() {
    // Two closed tetrahedra sharing one edge: that edge has four triangles.
    let dir = tempfile::tempdir().unwrap();
    let v = [
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0],
        [1.0, 0.0, 0.5],
        [0.5, 1.0, 0.5],
        [-1.0, 0.0, 0.5],
        [-0.5, -1.0, 0.5],
    ];
    let tet = |a, b, c, d| [[a, b, c], [a, c, d], [a, d, b], [b, d, c]];
    let t: Vec<[usize; 3]> = tet(0, 1, 2, 3).into_iter().chain(tet(0, 1, 4, 5)).collect();
    let p = write_text(dir.path(), "bowtie.obj", &obj_text(&v, &t));
    let (_, notes) = load(&p).unwrap();
    assert_eq!(notes.non_manifold_edges, 1);
    assert_eq!((notes.boundary_edges, notes.components), (0, 1));
    assert!(!notes.is_closed());
    let what = notes.defects().unwrap();
    assert!(what.contains("not manifold: 1 edge"), "{what}");
}

#[test]
fn repairs_are_made_and_counted() {
    let dir = tempfile::tempdir().unwrap();
    let (v, t) = cube();
    // One triangle flipped: made consistent.
    let mut t1 = t.clone();
    t1[4].swap(1, 2);
    let (m, notes) = load(&write_text(dir.path(), "one.obj", &obj_text(&v, &t1))).unwrap();
    assert_eq!(notes.flipped_for_consistency, 1);
    assert!(!notes.reversed_inward);
    assert!((m.volume() - 1.0).abs() < 1e-12);
    // All flipped (normals inward): reversed.
    let t2: Vec<[usize; 3]> = t.iter().map(|x| [x[0], x[2], x[1]]).collect();
    let (m, notes) = load(&write_text(dir.path(), "inward.obj", &obj_text(&v, &t2))).unwrap();
    assert!(notes.reversed_inward);
    assert!((m.volume() - 1.0).abs() < 1e-12);
    // A zero-area triangle (a corner repeated) is dropped.
    let mut t3 = t.clone();
    t3.push([0, 1, 1]);
    let (m, notes) = load(&write_text(
        dir.path(),
        "degenerate.obj",
        &obj_text(&v, &t3),
    ))
    .unwrap();
    assert_eq!(notes.dropped_degenerate, 1);
    assert_eq!(m.triangles.len(), 12);
    // Duplicated vertices (as in STL) are welded.
    let mut v4 = v.clone();
    v4.push(v[7]);
    let mut t4 = t.clone();
    t4[11] = t4[11].map(|i| if i == 7 { 8 } else { i });
    let (m, notes) = load(&write_text(dir.path(), "dup.obj", &obj_text(&v4, &t4))).unwrap();
    assert_eq!(notes.welded_vertices, 1);
    assert_eq!(m.vertices.len(), 8);
}

fn hand_dir(dir: &Path) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    std::fs::create_dir_all(dir.join("hands")).unwrap();
    std::fs::copy(
        root.join("hands/paper_hand.toml"),
        dir.join("hands/paper_hand.toml"),
    )
    .unwrap();
}

/// A scene in `unit` with one mesh entry `mesh_entry` (TOML lines) and a disc placement.
fn scene(dir: &Path, unit: &str, mesh_entry: &str) -> PathBuf {
    hand_dir(dir);
    let text = format!(
        r#"schema = "grasplan-scene/1"
name = "mesh test"
units = {{ length = "{unit}", angle = "deg" }}
hand = "hands/paper_hand.toml"

[[object.mesh]]
{mesh_entry}

[[placements]]
name = "bottom"
patch = {{ kind = "disc", center = [0, 0, -0.01], u = [1, 0, 0], v = [0, 1, 0], o = [1, 0, 0], t = [0, 1, 0], n = [0, 0, 1] }}
phi = {{ start = 0, stop = 0, step = 1, include_stop = true }}
psi = {{ start = 0, stop = 360, step = 90 }}
theta = {{ start = 0, stop = 120, step = 60 }}

[contact]
model = "linearized"
mu = 0.2
f_max = 10

[[task]]
name = "hold"
kind = "vertices"
vertices = [[0, 0, -1, 0, 0, 0]]
"#
    );
    let p = dir.join("scene.toml");
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn scene_errors_name_the_scene_the_field_and_the_mesh_file() {
    let dir = tempfile::tempdir().unwrap();
    // Every triangle of zero area: nothing to make parts of.
    let (v, t) = cube();
    let t: Vec<[usize; 3]> = t.iter().map(|x| [x[0], x[1], x[1]]).collect();
    write_text(dir.path(), "flat.obj", &obj_text(&v, &t));
    let p = scene(dir.path(), "mm", "name = \"cup\"\nfile = \"flat.obj\"");
    let e = load_scene(&p, &SceneOverrides::default()).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("scene.toml"), "{msg}");
    assert_eq!(e.field.as_deref(), Some("object.mesh[0] (`cup`).file"));
    assert!(e.line.is_some());
    assert!(
        msg.contains("flat.obj") && msg.contains("zero area"),
        "{msg}"
    );
    // A missing file, a bad scale, a bad setting, an unknown field.
    let p = scene(dir.path(), "mm", "name = \"cup\"\nfile = \"nowhere.stl\"");
    let msg = load_scene(&p, &SceneOverrides::default())
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("nowhere.stl") && msg.contains("does not exist"),
        "{msg}"
    );
    write_obj(
        dir.path(),
        "box.obj",
        &cuboid(nalgebra::Vector3::new(20.0, 20.0, 20.0)).unwrap(),
    );
    let p = scene(
        dir.path(),
        "mm",
        "name = \"cup\"\nfile = \"box.obj\"\nscale = -1",
    );
    let e = load_scene(&p, &SceneOverrides::default()).unwrap_err();
    assert_eq!(e.field.as_deref(), Some("object.mesh[0] (`cup`).scale"));
    let p = scene(
        dir.path(),
        "mm",
        "name = \"cup\"\nfile = \"box.obj\"\ndecomposition = { concavity = 2 }",
    );
    let e = load_scene(&p, &SceneOverrides::default()).unwrap_err();
    assert_eq!(
        e.field.as_deref(),
        Some("object.mesh[0] (`cup`).decomposition")
    );
    assert!(e.message.contains("concavity"), "{e}");
    let p = scene(
        dir.path(),
        "mm",
        "name = \"cup\"\nfile = \"box.obj\"\ncolour = 3",
    );
    let msg = load_scene(&p, &SceneOverrides::default())
        .unwrap_err()
        .to_string();
    assert!(msg.contains("colour"), "{msg}");
}

#[test]
fn mesh_scene_loads_with_stats_and_a_convex_box_is_one_part() {
    let dir = tempfile::tempdir().unwrap();
    write_obj(
        dir.path(),
        "box.obj",
        &cuboid(nalgebra::Vector3::new(20.0, 20.0, 20.0)).unwrap(),
    );
    let p = scene(
        dir.path(),
        "mm",
        "name = \"cube\"\nfile = \"box.obj\"\npose = { xyz = [0, 0, 20] }",
    );
    let s = load_scene(&p, &SceneOverrides::default()).unwrap();
    assert!(s.problem.warnings.is_empty(), "{:?}", s.problem.warnings);
    assert_eq!(s.problem.meshes.len(), 1);
    let m = &s.problem.meshes[0];
    assert!(m.convex && m.parts == 1 && m.triangles == 12 && !m.cached);
    assert_eq!(s.problem.object.parts()[0].name, "cube#0");
    // The pose moves the part: the box spans z ∈ [0, 40] in the object frame.
    let top = s.problem.object.support_function(&nalgebra::Vector3::z());
    let bottom = -s.problem.object.support_function(&-nalgebra::Vector3::z());
    assert!((top - 40.0).abs() < 1e-9 && bottom.abs() < 1e-9);
    // The cache beside the scene now holds it.
    let s2 = load_scene(&p, &SceneOverrides::default()).unwrap();
    assert!(s2.problem.meshes[0].cached);
    assert!(dir.path().join(".grasplan-cache").is_dir());
}

#[test]
fn mesh_a_thousand_times_the_hand_warns_of_a_unit_mistake() {
    // A 40 mm box written in mm, loaded by a scene in m: 40 m against a 0.07 m hand.
    let dir = tempfile::tempdir().unwrap();
    write_obj(
        dir.path(),
        "box.obj",
        &cuboid(nalgebra::Vector3::new(20.0, 20.0, 20.0)).unwrap(),
    );
    let p = scene(dir.path(), "m", "name = \"crate\"\nfile = \"box.obj\"");
    let s = load_scene(&p, &SceneOverrides::default()).unwrap();
    assert_eq!(s.problem.warnings.len(), 1, "{:?}", s.problem.warnings);
    let w = &s.problem.warnings[0];
    assert!(w.contains("`crate`") && w.contains("box.obj"), "{w}");
    assert!(
        w.contains("mm while the scene is in m") && w.contains("scale = 0.001"),
        "{w}"
    );
    // With the scale, no warning.
    let p = scene(
        dir.path(),
        "m",
        "name = \"crate\"\nfile = \"box.obj\"\nscale = 0.001",
    );
    let s = load_scene(&p, &SceneOverrides::default()).unwrap();
    assert!(s.problem.warnings.is_empty(), "{:?}", s.problem.warnings);
    // A mesh written in m in a scene in mm: a thousand times too small.
    write_obj(
        dir.path(),
        "small.obj",
        &cuboid(nalgebra::Vector3::new(0.02, 0.02, 0.02)).unwrap(),
    );
    let p = scene(dir.path(), "mm", "name = \"crate\"\nfile = \"small.obj\"");
    let s = load_scene(&p, &SceneOverrides::default()).unwrap();
    assert_eq!(s.problem.warnings.len(), 1, "{:?}", s.problem.warnings);
    assert!(
        s.problem.warnings[0].contains("m while the scene is in mm")
            && s.problem.warnings[0].contains("scale = 1000")
    );
}

#[test]
fn repaired_mesh_in_a_scene_gives_a_warning() {
    let dir = tempfile::tempdir().unwrap();
    let (v, t) = cube();
    let v: Vec<[f64; 3]> = v.iter().map(|p| p.map(|x| 40.0 * x - 20.0)).collect();
    let t: Vec<[usize; 3]> = t.iter().map(|x| [x[0], x[2], x[1]]).collect();
    write_text(dir.path(), "inward.obj", &obj_text(&v, &t));
    let p = scene(dir.path(), "mm", "name = \"cube\"\nfile = \"inward.obj\"");
    let s = load_scene(&p, &SceneOverrides::default()).unwrap();
    assert_eq!(s.problem.warnings.len(), 1, "{:?}", s.problem.warnings);
    assert!(
        s.problem.warnings[0].contains("inward") && s.problem.warnings[0].contains("inward.obj")
    );
}

#[test]
fn non_orientable_closed_surface_loads_with_its_conflicts_counted() {
    // The six-vertex projective plane: closed, every edge in two triangles, not orientable.
    let dir = tempfile::tempdir().unwrap();
    let v = [
        [0.0, 0.0, 0.0],
        [1.0, 0.1, 0.2],
        [0.3, 1.0, 0.1],
        [0.2, 0.4, 1.0],
        [0.9, 0.8, 0.7],
        [0.1, 0.9, 0.6],
    ];
    let t: Vec<[usize; 3]> = [
        [1, 2, 4],
        [1, 2, 6],
        [1, 3, 4],
        [1, 3, 5],
        [1, 5, 6],
        [2, 3, 5],
        [2, 3, 6],
        [2, 4, 5],
        [3, 4, 6],
        [4, 5, 6],
    ]
    .iter()
    .map(|x| x.map(|i| i - 1))
    .collect();
    let p = write_text(dir.path(), "rp2.obj", &obj_text(&v, &t));
    let (_, notes) = load(&p).unwrap();
    assert!(notes.orientation_conflicts > 0, "{notes:?}");
    assert_eq!((notes.boundary_edges, notes.non_manifold_edges), (0, 0));
    assert!(!notes.is_closed());
    assert!(notes.defects().unwrap().contains("not orientable"));
}

#[test]
fn obj_polygons_are_triangulated() {
    let dir = tempfile::tempdir().unwrap();
    let (v, _) = cube();
    let mut text = String::new();
    for p in &v {
        text += &format!("v {} {} {}\n", p[0], p[1], p[2]);
    }
    for q in &CUBE_QUADS {
        text += &format!("f {} {} {} {}\n", q[0] + 1, q[1] + 1, q[2] + 1, q[3] + 1);
    }
    let (m, _) = load(&write_text(dir.path(), "quads.obj", &text)).unwrap();
    assert_eq!(m.triangles.len(), 12);
    assert!((m.volume() - 1.0).abs() < 1e-12);
}

#[test]
fn object_file_meshes_are_relative_to_the_object_file_and_in_its_units() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir(dir.path().join("objects")).unwrap();
    // A 40 mm box written in cm numbers (4 × 4 × 4), in an object file in m with scale 0.01.
    write_obj(
        &dir.path().join("objects"),
        "box.obj",
        &cuboid(nalgebra::Vector3::new(2.0, 2.0, 2.0)).unwrap(),
    );
    std::fs::write(
        dir.path().join("objects/box.object.toml"),
        "schema = \"grasplan-object/1\"\nunits = { length = \"m\", angle = \"deg\" }\n\
         [[mesh]]\nname = \"box\"\nfile = \"box.obj\"\nscale = 0.01\n",
    )
    .unwrap();
    let p = scene(dir.path(), "mm", "name = \"unused\"\nfile = \"unused.obj\"");
    let text = std::fs::read_to_string(&p).unwrap().replace(
        "[[object.mesh]]\nname = \"unused\"\nfile = \"unused.obj\"",
        "[object]\nfile = \"objects/box.object.toml\"",
    );
    std::fs::write(&p, text).unwrap();
    let s = load_scene(&p, &SceneOverrides::default()).unwrap();
    // 2 (cm numbers) × 0.01 (m) = 0.02 m = 20 mm half extent.
    let x = s.problem.object.support_function(&nalgebra::Vector3::x());
    assert!((x - 20.0).abs() < 1e-9, "{x}");
    assert_eq!(s.problem.meshes[0].name, "box");
    assert!(s.problem.warnings.is_empty(), "{:?}", s.problem.warnings);
}
