mod quality_fixtures;
use grasplan::quality::q;
use quality_fixtures::*;

#[test]
fn explore() {
    let s = paper_settings();
    for (name, g, t) in [
        ("bulb a,a", bulb_grasp_a(), bulb_task(1.0)),
        ("bulb b,b", bulb_grasp_b(), bulb_task(-1.0)),
        ("bulb a,b", bulb_grasp_a(), bulb_task(-1.0)),
        ("bulb b,a", bulb_grasp_b(), bulb_task(1.0)),
        ("bottle a,a", bottle_grasp_a(), bottle_task(true)),
        ("bottle b,b", bottle_grasp_b(), bottle_task(false)),
        ("bottle a,b", bottle_grasp_a(), bottle_task(false)),
        ("bottle b,a", bottle_grasp_b(), bottle_task(true)),
    ] {
        let r = q(&g, &s, &t).unwrap();
        println!("{name}: {r:?}");
    }
    for r in [
        [11.326, 0.0, -18.576],
        [-11.179, -15.777, -18.567],
        [-11.178, 15.778, -18.567],
    ] {
        let p = grasplan::geometry::Vector3::from(r);
        let d: Vec<f64> = hexahedron_faces()
            .iter()
            .map(|(n, d)| n.dot(&p) - d)
            .collect();
        println!(
            "{r:?} face excess {d:.4?} ellipsoid {:.4}",
            (r[0] * r[0] + r[1] * r[1]) / 100.0 + r[2] * r[2] / 400.0
        );
    }
}
