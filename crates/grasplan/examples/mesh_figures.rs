//! Decomposition figures of the bundled meshes: part count, volume error, V-HACD time, and
//! the load time with the cache cold and warm.
//!
//! ```sh
//! cargo run --release -p grasplan --example mesh_figures [resolution=N] [concavity=C] [max_parts=N] [MESH...]
//! ```
//!
//! Without arguments it measures `examples/meshes/mug.obj` and `examples/meshes/torus.stl`
//! with the default settings; the cache is a temporary directory, removed at the end.

use std::path::PathBuf;
use std::time::Instant;

use grasplan::mesh::{load_decomposed, CacheOutcome, DecompositionSettings};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/meshes");
    let mut settings = DecompositionSettings::default();
    let mut meshes: Vec<PathBuf> = Vec::new();
    for arg in std::env::args().skip(1) {
        match arg.split_once('=') {
            Some(("resolution", v)) => settings.resolution = v.parse()?,
            Some(("concavity", v)) => settings.concavity = v.parse()?,
            Some(("max_parts", v)) => settings.max_parts = v.parse()?,
            Some(("max_hull_vertices", v)) => settings.max_hull_vertices = v.parse()?,
            _ => meshes.push(PathBuf::from(arg)),
        }
    }
    if meshes.is_empty() {
        meshes = vec![root.join("mug.obj"), root.join("torus.stl")];
    }
    let cache = std::env::temp_dir().join(format!("grasplan-mesh-figures-{}", std::process::id()));
    println!(
        "settings: resolution {}, concavity {}, max_parts {}, max_hull_vertices {}, volume_grid {}",
        settings.resolution,
        settings.concavity,
        settings.max_parts,
        settings.max_hull_vertices,
        settings.volume_grid
    );
    for path in &meshes {
        let uncached = load_decomposed(path, 1.0, &settings, None)?;
        let t0 = Instant::now();
        let cold = load_decomposed(path, 1.0, &settings, Some(&cache))?;
        let cold_s = t0.elapsed().as_secs_f64();
        let t1 = Instant::now();
        let warm = load_decomposed(path, 1.0, &settings, Some(&cache))?;
        let warm_s = t1.elapsed().as_secs_f64();
        assert!(matches!(warm.cache, CacheOutcome::Hit(_)));
        let e = &uncached
            .volume_error
            .expect("the bundled meshes are closed");
        println!(
            "{}: {} triangles, {} parts{}, decomposition {:.3} s; volume error {:.2} % \
             (covered {:.2} %, excess {:.2} %, grid check {:.3} %); load cold {:.3} s, warm {:.4} s",
            path.file_name().map(|n| n.to_string_lossy()).unwrap_or_default(),
            uncached.mesh.triangles.len(),
            uncached.decomposition.parts.len(),
            if uncached.decomposition.convex { " (convex)" } else { "" },
            uncached.decomposition_s,
            100.0 * e.error,
            100.0 * e.covered_fraction,
            100.0 * e.excess_fraction,
            100.0 * e.grid_volume_check,
            cold_s,
            warm_s,
        );
        let _ = cold;
    }
    let _ = std::fs::remove_dir_all(&cache);
    Ok(())
}
