//! The decomposition cache: hit on the second load with bit-identical parts; a corrupt,
//! truncated or mismatched entry is recomputed with a warning; an unwritable directory is a
//! warning; any change of the mesh, the scale or a setting is a new entry.

mod mesh_support;

use grasplan::mesh::procedural::l_block;
use grasplan::mesh::{cache, load_decomposed, CacheOutcome, DecomposedMesh, DecompositionSettings};
use mesh_support::*;
use std::path::{Path, PathBuf};

fn setup() -> (tempfile::TempDir, PathBuf, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let mesh = write_obj(dir.path(), "l.obj", &l_block(40.0, 15.0, 20.0).unwrap());
    let cache = dir.path().join(cache::DIR_NAME);
    (dir, mesh, cache)
}

fn load(mesh: &Path, cache: &Path) -> DecomposedMesh {
    load_decomposed(mesh, 1.0, &DecompositionSettings::default(), Some(cache)).unwrap()
}

fn written(d: &DecomposedMesh) -> PathBuf {
    match &d.cache {
        CacheOutcome::Written(p) => p.clone(),
        other => panic!("expected a written entry, got {other:?}"),
    }
}

fn assert_same_parts(a: &DecomposedMesh, b: &DecomposedMesh) {
    assert_eq!(a.decomposition.parts, b.decomposition.parts);
    assert_eq!(a.decomposition.part_points, b.decomposition.part_points);
    assert_eq!(a.volume_error, b.volume_error);
}

#[test]
fn second_load_reads_bit_identical_parts_from_the_cache() {
    let (_dir, mesh, cache) = setup();
    let first = load(&mesh, &cache);
    let file = written(&first);
    assert!(file.starts_with(&cache) && file.extension().unwrap() == "parts");
    assert!(first.warnings.is_empty());
    let second = load(&mesh, &cache);
    assert_eq!(second.cache, CacheOutcome::Hit(file));
    assert!(second.warnings.is_empty());
    assert_same_parts(&first, &second);
    // No temporary file is left behind.
    let names: Vec<_> = std::fs::read_dir(&cache)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 1, "{names:?}");
}

#[test]
fn corrupt_or_truncated_cache_entry_is_recomputed_with_a_warning() {
    let (_dir, mesh, cache) = setup();
    let first = load(&mesh, &cache);
    let file = written(&first);
    let good = std::fs::read(&file).unwrap();
    for (what, bytes) in [
        ("flipped byte", {
            let mut b = good.clone();
            let mid = b.len() / 2;
            b[mid] ^= 0x55;
            b
        }),
        ("truncated", good[..good.len() / 3].to_vec()),
        ("garbage", b"not a cache file".to_vec()),
    ] {
        std::fs::write(&file, &bytes).unwrap();
        let again = load(&mesh, &cache);
        assert_eq!(again.warnings.len(), 1, "{what}: {:?}", again.warnings);
        assert!(
            again.warnings[0].contains("unusable") && again.warnings[0].contains("recomputing")
        );
        assert_eq!(again.cache, CacheOutcome::Written(file.clone()), "{what}");
        assert_same_parts(&first, &again);
        // Rewritten: the next load hits.
        assert!(
            matches!(load(&mesh, &cache).cache, CacheOutcome::Hit(_)),
            "{what}"
        );
    }
}

#[test]
fn cache_entry_with_another_key_is_a_miss_with_a_warning() {
    let (_dir, mesh, cache) = setup();
    let first = load(&mesh, &cache);
    let file = written(&first);
    let entry = cache::Entry {
        parts: first.decomposition.part_points.clone(),
        convex: false,
        volume_error: first.volume_error,
    };
    cache::write(&file, &[7u8; 32], &entry).unwrap();
    let again = load(&mesh, &cache);
    assert!(
        again.warnings[0].contains("key mismatch"),
        "{:?}",
        again.warnings
    );
    assert!(matches!(again.cache, CacheOutcome::Written(_)));
}

#[test]
fn unwritable_cache_directory_is_a_warning_not_an_error() {
    let (dir, mesh, _) = setup();
    // A directory below a regular file cannot be created (whatever the user's rights).
    let blocker = dir.path().join("blocker");
    std::fs::write(&blocker, "a file").unwrap();
    let cache = blocker.join("cache");
    let d = load(&mesh, &cache);
    assert_eq!(d.cache, CacheOutcome::NotCached);
    assert_eq!(d.warnings.len(), 1);
    assert!(d.warnings[0].contains("cannot write"), "{:?}", d.warnings);
    assert!(!d.decomposition.parts.is_empty());
}

#[test]
fn changing_the_mesh_the_scale_or_a_setting_changes_the_key() {
    let (dir, mesh, cache) = setup();
    let bytes = std::fs::read(&mesh).unwrap();
    let s = DecompositionSettings::default();
    let k = cache::key(&bytes, 1.0, &s);
    assert_eq!(k, cache::key(&bytes, 1.0, &s));
    let mut other = bytes.clone();
    other.push(b'\n');
    assert_ne!(k, cache::key(&other, 1.0, &s));
    assert_ne!(k, cache::key(&bytes, 2.0, &s));
    for changed in [
        DecompositionSettings {
            resolution: 65,
            ..s
        },
        DecompositionSettings {
            concavity: 0.011,
            ..s
        },
        DecompositionSettings { max_parts: 31, ..s },
        DecompositionSettings {
            max_hull_vertices: 63,
            ..s
        },
        DecompositionSettings {
            volume_grid: 129,
            ..s
        },
    ] {
        assert_ne!(k, cache::key(&bytes, 1.0, &changed), "{changed:?}");
    }
    // A new setting is a new entry, not a hit of the old one.
    load(&mesh, &cache);
    let d = load_decomposed(
        &mesh,
        1.0,
        &DecompositionSettings {
            concavity: 0.02,
            ..s
        },
        Some(&cache),
    )
    .unwrap();
    assert!(matches!(d.cache, CacheOutcome::Written(_)));
    assert_eq!(std::fs::read_dir(&cache).unwrap().count(), 2);
    drop(dir);
}

#[test]
fn decomposition_is_deterministic() {
    let (_dir, mesh, _) = setup();
    let s = DecompositionSettings::default();
    let a = load_decomposed(&mesh, 1.0, &s, None).unwrap();
    let b = load_decomposed(&mesh, 1.0, &s, None).unwrap();
    assert_eq!(a.cache, CacheOutcome::NotCached);
    assert_same_parts(&a, &b);
}
