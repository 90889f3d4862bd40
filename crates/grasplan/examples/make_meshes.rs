//! Writes the bundled example meshes: `examples/meshes/mug.obj` (a mug with a handle, see
//! `grasplan::mesh::procedural::mug`) and `examples/meshes/torus.stl` (binary STL).
//!
//! ```sh
//! cargo run -p grasplan --example make_meshes            # writes into examples/meshes/
//! cargo run -p grasplan --example make_meshes -- OUTDIR
//! ```

use std::fs::File;
use std::io::BufWriter;
use std::path::PathBuf;

use grasplan::mesh::procedural::{mug, torus, MugDimensions};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/meshes"));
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
    Ok(())
}
