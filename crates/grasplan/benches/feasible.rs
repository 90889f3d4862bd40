//! Algorithm 1 on the paper's case studies, one thread: the bulb (320 placements) and the
//! bottle (640 placements). The paper's MATLAB took 55.40 and 184.65 minutes.

use criterion::{criterion_group, criterion_main, Criterion};
use grasplan::feasible::{search, FeasibleSettings};
use grasplan::geometry::paper_objects::{bottle, bulb};
use grasplan::hand::placement::{paper_bottle_placements, paper_bulb_placements};
use grasplan::hand::HandModel;

fn bench(c: &mut Criterion) {
    let hand = HandModel::paper_hand();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let settings = FeasibleSettings {
        coupling_tolerance: 1e-3,
        ..Default::default()
    };
    let bulb_set = paper_bulb_placements();
    let bottle_set = paper_bottle_placements();
    let mut group = c.benchmark_group("algorithm_1_one_thread");
    for (name, object, set) in [
        ("bulb_320", bulb(), bulb_set),
        ("bottle_640", bottle(), bottle_set),
    ] {
        let placements = set.placements(0, &hand.palm().point, &object).unwrap();
        let names = vec![set.name.clone()];
        group.bench_function(name, |b| {
            b.iter(|| {
                pool.install(|| {
                    search(
                        &object,
                        &hand,
                        placements.clone(),
                        &names,
                        &settings,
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
