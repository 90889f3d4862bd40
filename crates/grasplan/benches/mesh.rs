//! Mesh kernels on the bundled meshes: the convex decomposition (V-HACD, hulls, volume
//! error), the volume-error estimate alone, and a load from the cache.
//!
//! Run: `cargo bench -p grasplan --bench mesh -- --warm-up-time 1 --measurement-time 3`.
//!
//! Figures (criterion medians, wall time, default settings; 2-core machine shared with
//! other builds):
//!
//! | bench                        | torus.stl (2,304 triangles, 11 parts) | mug.obj (5,424 triangles, 17 parts) |
//! |------------------------------|---------------------------------------|-------------------------------------|
//! | `mesh/decompose/…`           | 315 ms                                | 341 ms                              |
//! | `mesh/volume_error/…`        | 5.0 ms                                | 3.0 ms                              |
//! | `mesh/cached_load/…`         | 5.4 ms                                | 10.1 ms                             |
//!
//! `decompose` is V-HACD and the parts' hulls (the volume error is the separate row);
//! `cached_load` reads and validates the mesh file, hashes it and rebuilds the parts from
//! the cache entry.

use std::hint::black_box;
use std::path::PathBuf;

use criterion::{criterion_group, criterion_main, Criterion};
use grasplan::mesh::{decompose, load_decomposed, volume_error, DecompositionSettings, TriMesh};

fn meshes() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples/meshes")
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("mesh");
    g.sample_size(10);
    let settings = DecompositionSettings::default();
    let cache = std::env::temp_dir().join(format!("grasplan-mesh-bench-{}", std::process::id()));
    for name in ["torus.stl", "mug.obj"] {
        let path = meshes().join(name);
        let (mesh, _) = TriMesh::load(&path, 1.0).unwrap();
        g.bench_function(format!("decompose/{name}"), |b| {
            b.iter(|| decompose(&path, black_box(&mesh), &settings).unwrap())
        });
        let parts = decompose(&path, &mesh, &settings).unwrap().parts;
        g.bench_function(format!("volume_error/{name}"), |b| {
            b.iter(|| volume_error(black_box(&mesh), &parts, settings.volume_grid))
        });
        load_decomposed(&path, 1.0, &settings, Some(&cache)).unwrap();
        g.bench_function(format!("cached_load/{name}"), |b| {
            b.iter(|| load_decomposed(&path, 1.0, &settings, Some(&cache)).unwrap())
        });
    }
    g.finish();
    let _ = std::fs::remove_dir_all(&cache);
}

criterion_group!(benches, bench);
criterion_main!(benches);
