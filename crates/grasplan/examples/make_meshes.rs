//! Writes the bundled example meshes: `examples/meshes/mug.obj` (a mug with a handle, see
//! `grasplan::mesh::procedural::mug`) and `examples/meshes/torus.stl` (binary STL), and the
//! 17 objects of the batch example in `examples/batch/meshes/` (boxes, icospheres, tori and
//! L-blocks sized for the paper's hand, OBJ).
//!
//! ```sh
//! cargo run -p grasplan --example make_meshes            # writes into examples/
//! cargo run -p grasplan --example make_meshes -- OUTDIR  # OUTDIR/meshes, OUTDIR/batch/meshes
//! ```

use std::fs::File;
use std::io::BufWriter;
use std::path::PathBuf;

use grasplan::geometry::Vector3;
use grasplan::mesh::procedural::{cuboid, icosphere, l_block, mug, torus, MugDimensions};
use grasplan::mesh::TriMesh;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let root = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples"));
    let dir = root.join("meshes");
    std::fs::create_dir_all(&dir)?;

    let d = MugDimensions::default();
    let m = mug(&d)?;
    let path = dir.join("mug.obj");
    let comment = format!(
        "A mug with a handle, made by crates/grasplan/examples/make_meshes.rs (mm).\n\
         Outer radius {} mm, wall {} mm, height {} mm, bottom {} mm, handle tube radius {} mm.\n\
         {} vertices, {} triangles; closed, manifold, outward-oriented.",
        d.outer_radius,
        d.wall,
        d.height,
        d.bottom,
        d.handle_radius,
        m.vertices.len(),
        m.triangles.len()
    );
    m.write_obj(&mut BufWriter::new(File::create(&path)?), &comment)?;
    println!(
        "{}: {} triangles, volume {:.1} mm³",
        path.display(),
        m.triangles.len(),
        m.volume()
    );

    let t = torus(22.0, 7.0, 48, 24)?;
    let path = dir.join("torus.stl");
    t.write_stl_binary(&mut BufWriter::new(File::create(&path)?))?;
    println!(
        "{}: {} triangles, volume {:.1} mm³",
        path.display(),
        t.triangles.len(),
        t.volume()
    );

    let dir = root.join("batch/meshes");
    std::fs::create_dir_all(&dir)?;
    let mut batch: Vec<(String, TriMesh, String)> = Vec::new();
    for (i, h) in [
        [15.0, 15.0, 15.0],
        [20.0, 12.0, 12.0],
        [10.0, 10.0, 25.0],
        [18.0, 14.0, 8.0],
        [12.0, 12.0, 20.0],
        [22.0, 10.0, 10.0],
    ]
    .iter()
    .enumerate()
    {
        let what = format!("box, half-extents {} × {} × {} mm", h[0], h[1], h[2]);
        batch.push((format!("box_{i}"), cuboid(Vector3::from(*h))?, what));
    }
    for (i, r) in [14.0, 17.0, 20.0, 23.0, 26.0].iter().enumerate() {
        let what = format!("icosphere of radius {r} mm (2 subdivisions)");
        batch.push((format!("sphere_{i}"), icosphere(*r, 2)?, what));
    }
    for (i, (major, minor)) in [(16.0, 6.0), (20.0, 5.0), (14.0, 8.0)].iter().enumerate() {
        let what = format!("torus, radii {major} and {minor} mm");
        batch.push((format!("torus_{i}"), torus(*major, *minor, 32, 16)?, what));
    }
    for (i, (a, b, h)) in [(30.0, 15.0, 20.0), (36.0, 14.0, 16.0), (26.0, 12.0, 30.0)]
        .iter()
        .enumerate()
    {
        let what = format!("L-block {a} × {a} mm, arm {b} mm, height {h} mm");
        batch.push((format!("lblock_{i}"), l_block(*a, *b, *h)?, what));
    }
    for (name, m, what) in &batch {
        let path = dir.join(format!("{name}.obj"));
        let comment = format!(
            "{what}; made by crates/grasplan/examples/make_meshes.rs (mm).\n\
             {} vertices, {} triangles.",
            m.vertices.len(),
            m.triangles.len()
        );
        m.write_obj(&mut BufWriter::new(File::create(&path)?), &comment)?;
    }
    println!("{}: {} meshes", dir.display(), batch.len());
    Ok(())
}
