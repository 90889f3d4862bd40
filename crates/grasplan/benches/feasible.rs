//! Algorithm 1 on the paper's case studies, one thread: the bulb (320 placements) and the
//! bottle (640 placements). The paper's MATLAB took 55.40 and 184.65 minutes.

use criterion::{criterion_group, criterion_main, Criterion};
use grasplan::feasible::{search, FeasibleSettings};
use grasplan::geometry::paper_objects::{bottle, bulb};
use grasplan::geometry::{Point3, Vector3};
use grasplan::hand::placement::{Grid, Patch, PlacementSet};
use grasplan::hand::HandModel;
use std::f64::consts::PI;

fn theta() -> Grid {
    Grid::Range {
        start: 0.0,
        stop: 2.0 * PI / 3.0,
        step: PI / 12.0,
        include_stop: false,
    }
}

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
    let bulb_set = PlacementSet {
        name: "sphere S".into(),
        patch: Patch::Sphere {
            center: Point3::origin(),
            radius: 20.0,
            phi: Grid::Range {
                start: 0.0,
                stop: PI / 2.0,
                step: PI / 8.0,
                include_stop: true,
            },
            psi: Grid::Range {
                start: 0.0,
                stop: 2.0 * PI,
                step: PI / 4.0,
                include_stop: false,
            },
        },
        theta: theta(),
    };
    let bottle_set = PlacementSet {
        name: "upper face of E".into(),
        patch: Patch::Disc {
            center: Point3::new(0.0, 0.0, 10.0),
            u: Vector3::x(),
            v: Vector3::y(),
            o: Vector3::y(),
            t: Vector3::x(),
            n: -Vector3::z(),
            phi: Grid::Range {
                start: 0.0,
                stop: 8.0,
                step: 2.0,
                include_stop: true,
            },
            psi: Grid::Range {
                start: 0.0,
                stop: 2.0 * PI,
                step: PI / 8.0,
                include_stop: false,
            },
        },
        theta: theta(),
    };
    let mut group = c.benchmark_group("algorithm_1_one_thread");
    for (name, object, set) in [
        ("bulb_320", bulb(), bulb_set),
        ("bottle_640", bottle(), bottle_set),
    ] {
        let placements = set.placements(0, &hand.palm().point).unwrap();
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
