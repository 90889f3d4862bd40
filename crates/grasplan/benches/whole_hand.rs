//! Whole-hand closing (`search.closing = "first-contact"`): the mug with the Allegro hand,
//! 1,000 approach placements, approach to contact, each finger to its first touch of the
//! mug, the palm or another finger, on two threads (the machine's) and on one; and the box
//! with the Franka hand, 900 placements, on two threads. The scene files are the bundled
//! examples (`examples/mug_allegro.toml`, `examples/box_franka.toml`).

use criterion::{criterion_group, criterion_main, Criterion};
use grasplan::feasible::search;
use grasplan::files::scene::{load_scene, SceneOverrides};
use std::path::Path;

fn bench(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut group = c.benchmark_group("whole_hand");
    group.sample_size(10);
    for (name, file, threads) in [
        (
            "mug_allegro_1000_two_threads",
            "examples/mug_allegro.toml",
            2,
        ),
        (
            "mug_allegro_1000_one_thread",
            "examples/mug_allegro.toml",
            1,
        ),
        ("box_franka_900_two_threads", "examples/box_franka.toml", 2),
    ] {
        let scene = load_scene(&root.join(file), &SceneOverrides::default()).unwrap();
        let p = &scene.problem;
        let placements = p.placement_sets[0]
            .placements(0, &p.hand.palm().point, &p.object)
            .unwrap();
        let names = vec![p.placement_sets[0].name.clone()];
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        group.bench_function(name, |b| {
            b.iter(|| {
                pool.install(|| {
                    search(
                        &p.object,
                        &p.hand,
                        placements.clone(),
                        &names,
                        &p.feasible,
                        &|_| {},
                    )
                    .unwrap()
                })
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
