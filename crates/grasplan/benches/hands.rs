//! Real hands: loading each bundled hand (robot file, manifest, fingertip hulls), and the
//! forward kinematics of every finger of the four-finger Allegro hand at one configuration
//! (the pose of each finger's last link).

use criterion::{criterion_group, criterion_main, Criterion};
use grasplan::files::hand::load_any_hand;
use grasplan::files::LengthUnit;
use std::hint::black_box;
use std::path::Path;

fn bench(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let hands = [
        ("paper_hand_urdf", "examples/hands/paper_hand.urdf"),
        ("barrett_bh280", "hands/barrett_bh280/derived/bh_alone.urdf"),
        (
            "franka_hand",
            "hands/franka_panda_hand/dex-urdf/robots/hands/panda_gripper/panda_gripper_glb.urdf",
        ),
        (
            "allegro_right",
            "hands/wonik_allegro/allegro_hand_ros_v4/src/allegro_hand_description/allegro_hand_description_right.urdf",
        ),
    ];
    let mut group = c.benchmark_group("load_hand");
    for (name, file) in hands {
        let path = root.join(file);
        group.bench_function(name, |b| {
            b.iter(|| load_any_hand(black_box(&path), LengthUnit::Millimetre).unwrap())
        });
    }
    group.finish();

    let (allegro, _) = load_any_hand(&root.join(hands[3].1), LengthUnit::Millimetre).unwrap();
    c.bench_function("allegro_forward_kinematics_all_fingers", |b| {
        b.iter(|| {
            let mut acc = 0.0;
            for f in allegro.fingers() {
                let (lo, hi) = f.s_range();
                acc += f.link_pose(black_box(0.5 * (lo + hi))).translation.vector.x;
            }
            acc
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
