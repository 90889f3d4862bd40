//! Reproduction of Examples 1 and 2 (paper Section 5) with the printed optimal contacts, and
//! the alternative readings examined in `REPRODUCTION.md` (section 2). Values are pinned to
//! 5e-6 absolute (they are LP optima, reproducible to ~1e-12; the slack covers rounding of
//! the printed digits in the table only).

mod quality_fixtures;
use grasplan::contact::wrench_generators;
use grasplan::contact::{ContactModel, GraspContact, TangentBasis, Wrench};
use grasplan::geometry::Vector3;
use grasplan::quality::{q, QualitySettings};
use grasplan::quality::{reference, GraspEvaluator, Quality};
use grasplan::task::Task;
use quality_fixtures::*;

/// A rule giving a fingertip's inward normal from its position.
type NormalRule<'a> = dyn Fn([f64; 3]) -> Vector3 + 'a;

/// Pinning tolerance of our values.
const PIN: f64 = 5e-6;

fn value(g: &[GraspContact], s: &QualitySettings, t: &Task) -> f64 {
    q(g, s, t).unwrap().value().unwrap()
}

/// Example 1 with the paper's stated model (Section 5: μ = 0.2, f^U = 10 N, l = 10, K = 500
/// over 5 s, mm / N / N·mm, palm frictional with its printed o_p, t_p, `Paper` basis at the
/// fingertips). Paper: 0.8322, 0.8321, 1.1020, 1.1022.
#[test]
fn example_1_bulb_q_with_the_papers_stated_model() {
    let s = paper_settings();
    let (ga, gb) = (bulb_grasp_a(), bulb_grasp_b());
    let (wa, wb) = (bulb_task(1.0), bulb_task(-1.0));
    let ours = [
        value(&ga, &s, &wa),
        value(&gb, &s, &wb),
        value(&ga, &s, &wb),
        value(&gb, &s, &wa),
    ];
    let want = [0.776561, 0.770591, 1.097611, 1.103172];
    for (o, w) in ours.iter().zip(want) {
        assert!((o - w).abs() < PIN, "{ours:?}");
    }
    // The paper's qualitative claim holds: each grasp is best for its own task and over
    // unity for the other.
    assert!(ours[0] < ours[3] && ours[1] < ours[2] && ours[2] > 1.0 && ours[3] > 1.0);
}

/// Example 2 with the fingertip normals of the hexahedron faces the printed points lie
/// outside of. Paper: 0.9844 (both), 1.3321 (both crosses).
#[test]
fn example_2_bottle_q_with_hexahedron_face_normals() {
    let s = paper_settings();
    let (ga, gb) = (bottle_grasp_a(), bottle_grasp_b());
    let (wa, wb) = (bottle_task(true), bottle_task(false));
    let ours = [
        value(&ga, &s, &wa),
        value(&gb, &s, &wb),
        value(&ga, &s, &wb),
        value(&gb, &s, &wa),
    ];
    let want = [2.014966, 2.014818, 2.593362, 2.593167];
    for (o, w) in ours.iter().zip(want) {
        assert!((o - w).abs() < PIN, "{ours:?}");
    }
    assert!(ours[0] < ours[3] && ours[1] < ours[2]);
}

/// Our Q is the LP optimum: the paper's dual (31) over all 14 640 Minkowski-sum points,
/// solved independently by clarabel, gives the same σ_min at the critical samples.
#[test]
fn dual_31_confirms_our_bulb_values_at_the_critical_samples() {
    let s = paper_settings();
    for (g, t) in [
        (bulb_grasp_a(), bulb_task(1.0)),
        (bulb_grasp_b(), bulb_task(-1.0)),
        (bulb_grasp_a(), bulb_task(-1.0)),
    ] {
        let Quality::Holds {
            q: qv,
            critical_index,
            ..
        } = q(&g, &s, &t).unwrap()
        else {
            panic!()
        };
        let gen = wrench_generators(&g, &s.model, s.tangent_basis).unwrap();
        let dual = reference::sigma_min_dual31(&gen, &-t.samples()[critical_index].wrench).unwrap();
        let d = dual.sigma().unwrap();
        println!("k̂ = {critical_index}: compact LP {qv:.9}, dual (31) {d:.9}");
        assert!((d - qv).abs() < 1e-7 * qv);
    }
}

/// Algorithm 2's warm starts along the bulb trajectory: most steps need no pivot
/// (Proposition 5).
#[test]
fn warm_starts_along_the_bulb_task_mostly_need_no_pivot() {
    let mut ev = GraspEvaluator::new(&bulb_grasp_a(), &paper_settings()).unwrap();
    ev.quality(&bulb_task(1.0)).unwrap();
    let c = ev.solve_counts();
    println!("{c:?}");
    assert_eq!(c.solves, 500);
    assert_eq!(c.cold, 1);
    assert!(c.warm_zero_pivot > 250, "{c:?}");
}

fn rot_tangents(
    g: &[GraspContact],
    angle: f64,
    swap: bool,
    fingertips_only: bool,
) -> Vec<GraspContact> {
    let frames = grasplan::contact::contact_frames(g, TangentBasis::Paper).unwrap();
    g.iter()
        .zip(frames)
        .enumerate()
        .map(|(i, (c, f))| {
            if fingertips_only && i == 3 {
                return c.clone();
            }
            let (o, t) = if swap { (f.t, -f.o) } else { (f.o, f.t) };
            let o2 = o * angle.cos() + t * angle.sin();
            let t2 = f.normal.cross(&o2);
            let mut c = c.clone();
            c.tangent = None;
            c.with_tangents(o2, t2).unwrap()
        })
        .collect()
}

fn qv(g: &[GraspContact], s: &QualitySettings, t: &Task) -> String {
    match q(g, s, t).unwrap().value() {
        Some(v) => format!("{v:.6}"),
        None => "cannot".into(),
    }
}

fn shifted(sign: f64) -> Task {
    let f = bulb_formulas(sign);
    let refs = [&*f[0], &*f[1], &*f[2], &*f[3], &*f[4], &*f[5]];
    let tr = grasplan::task::FormulaTrajectory::new(refs, 5.0, 500).unwrap();
    Task::from_vertices(
        "s",
        (0..500)
            .map(|k| tr.wrench_at((k + 1) as f64 * 0.01).unwrap())
            .collect(),
    )
    .unwrap()
}

#[test]
fn alternative_readings_of_example_1_table() {
    let s = paper_settings();
    let ga = bulb_grasp_a();
    let gb = bulb_grasp_b();
    let (wa, wb) = (bulb_task(1.0), bulb_task(-1.0));
    let four = |label: &str,
                ga: &[GraspContact],
                gb: &[GraspContact],
                s: &QualitySettings,
                wa: &Task,
                wb: &Task| {
        println!(
            "{label:40} aa {} bb {} ab {} ba {}",
            qv(ga, s, wa),
            qv(gb, s, wb),
            qv(ga, s, wb),
            qv(gb, s, wa)
        );
    };
    four("paper reading", &ga, &gb, &s, &wa, &wb);
    four("t_k=(k+1)T/K", &ga, &gb, &s, &shifted(1.0), &shifted(-1.0));
    let neg = |t: &Task| t.map_wrenches(|w| -w);
    let swap = |t: &Task| t.map_wrenches(|w| Wrench::new(w[3], w[4], w[5], w[0], w[1], w[2]));
    four(
        "components read as [m; f]",
        &ga,
        &gb,
        &s,
        &swap(&wa),
        &swap(&wb),
    );

    four(
        "sign flipped (contacts apply +w)",
        &ga,
        &gb,
        &s,
        &neg(&wa),
        &neg(&wb),
    );
    for sc in [1e-3, 0.1, 10.0, 1e3] {
        let m = |t: &Task| {
            t.map_wrenches(|w| {
                let mut w = *w;
                w.fixed_rows_mut::<3>(3).scale_mut(sc);
                w
            })
        };
        four(&format!("moments x{sc}"), &ga, &gb, &s, &m(&wa), &m(&wb));
    }
    for (label, ang, swap) in [
        ("edges rotated pi/10", std::f64::consts::PI / 10.0, false),
        ("o,t swapped", 0.0, true),
        ("rot pi/2", std::f64::consts::FRAC_PI_2, false),
    ] {
        four(
            label,
            &rot_tangents(&ga, ang, swap, false),
            &rot_tangents(&gb, ang, swap, false),
            &s,
            &wa,
            &wb,
        );
        four(
            &format!("{label} tips only"),
            &rot_tangents(&ga, ang, swap, true),
            &rot_tangents(&gb, ang, swap, true),
            &s,
            &wa,
            &wb,
        );
    }
    let cen = QualitySettings {
        tangent_basis: TangentBasis::Centroid,
        ..s
    };
    let strip = |g: &[GraspContact]| {
        g.iter()
            .map(|c| {
                let mut c = c.clone();
                c.tangent = None;
                c
            })
            .collect::<Vec<_>>()
    };
    four(
        "centroid basis everywhere",
        &strip(&ga),
        &strip(&gb),
        &cen,
        &wa,
        &wb,
    );
    four("centroid basis tips", &ga, &gb, &cen, &wa, &wb);
    let ex = QualitySettings {
        model: ContactModel::ExactCone,
        ..s
    };
    four("exact cone", &ga, &gb, &ex, &wa, &wb);
    for l in [4, 6, 8, 12, 20] {
        let sl = QualitySettings {
            model: ContactModel::LinearizedFriction { edges: l },
            ..s
        };
        four(&format!("l = {l}"), &ga, &gb, &sl, &wa, &wb);
    }
    // palm frictionless
    let fl = |g: &[GraspContact]| {
        let mut g = g.to_vec();
        g[3].mu = 0.0;
        g
    };
    four("palm mu=0", &fl(&ga), &fl(&gb), &s, &wa, &wb);
    // wrench about the palm point or centroid
    for (label, p) in [("moments about palm", 3usize), ("moments about tip1", 0)] {
        let shift = |g: &[GraspContact], t: &Task| {
            let r = g[p].position.coords;
            t.map_wrenches(move |w| {
                let f = Vector3::new(w[0], w[1], w[2]);
                let m = Vector3::new(w[3], w[4], w[5]) + r.cross(&f);
                Wrench::new(f.x, f.y, f.z, m.x, m.y, m.z)
            })
        };
        println!(
            "{label:40} aa {} bb {} ab {} ba {}",
            qv(&ga, &s, &shift(&ga, &wa)),
            qv(&gb, &s, &shift(&gb, &wb)),
            qv(&ga, &s, &shift(&ga, &wb)),
            qv(&gb, &s, &shift(&gb, &wa))
        );
    }
    // bottle
    let (ba, bb) = (bottle_grasp_a(), bottle_grasp_b());
    let (pa, pb) = (bottle_task(true), bottle_task(false));
    four("bottle paper", &ba, &bb, &s, &pa, &pb);
    four("bottle exact", &ba, &bb, &ex, &pa, &pb);
    four("bottle sign flipped", &ba, &bb, &s, &neg(&pa), &neg(&pb));
    // t_k = (k+1)T/K gives the same sample set (the task is 5 s periodic): same Q.
    let a = value(&ga, &s, &shifted(1.0));
    assert!((a - value(&ga, &s, &wa)).abs() < 1e-9);
}

#[test]
fn moment_scale_and_bottle_normal_readings_table() {
    let s = paper_settings();
    let (ga, gb) = (bulb_grasp_a(), bulb_grasp_b());
    let (wa, wb) = (bulb_task(1.0), bulb_task(-1.0));
    for sc in [2.0, 5.0, 8.0, 12.0, 15.0, 20.0, 30.0] {
        let m = |t: &Task| {
            t.map_wrenches(|w| {
                let mut w = *w;
                w.fixed_rows_mut::<3>(3).scale_mut(sc);
                w
            })
        };
        println!(
            "moments x{sc}: aa {} bb {} ab {} ba {}",
            qv(&ga, &s, &m(&wa)),
            qv(&gb, &s, &m(&wb)),
            qv(&ga, &s, &m(&wb)),
            qv(&gb, &s, &m(&wa))
        );
    }
    let tips_a = [
        [11.326, 0.0, -18.576],
        [-11.179, -15.777, -18.567],
        [-11.178, 15.778, -18.567],
    ];
    let tips_b = [
        [11.177, 15.779, -18.567],
        [11.177, -15.779, -18.567],
        [-11.326, 0.0, -18.576],
    ];
    let faces = hexahedron_faces();
    let build = |tips: &[[f64; 3]; 3], palm_x: f64, normal: &dyn Fn([f64; 3]) -> Vector3| {
        let mut g: Vec<GraspContact> = tips.iter().map(|r| contact(*r, normal(*r))).collect();
        g.push(palm(
            [palm_x, 0.0, 10.0],
            [0.0, 0.0, -1.0],
            [0.0, 1.0, 0.0],
            [1.0, 0.0, 0.0],
        ));
        g
    };
    let xface = |r: [f64; 3]| -> Vector3 {
        // the ±x face by the sign of x
        let f = faces
            .iter()
            .find(|(n, _)| n.x.signum() == r[0].signum() && n.x.abs() > 0.9)
            .unwrap();
        -f.0
    };
    let bisect = |r: [f64; 3]| -> Vector3 {
        let p = Vector3::from(r);
        let mut v: Vec<&(Vector3, f64)> = faces.iter().collect();
        v.sort_by(|a, b| (b.0.dot(&p) - b.1).total_cmp(&(a.0.dot(&p) - a.1)));
        if r[1].abs() > 1.0 {
            -(v[0].0 + v[1].0).normalize()
        } else {
            -v[0].0
        }
    };
    let radial = |r: [f64; 3]| -> Vector3 { -Vector3::new(r[0], r[1], 0.0).normalize() };
    let ellip = |r: [f64; 3]| -> Vector3 {
        -Vector3::new(r[0] / 100.0, r[1] / 100.0, r[2] / 400.0).normalize()
    };
    let (pa, pb) = (bottle_task(true), bottle_task(false));
    let variants: [(&str, &NormalRule<'_>); 5] = [
        ("face farthest outside", &hexahedron_inward_normal),
        ("x faces", &xface),
        ("edge bisector", &bisect),
        ("radial horizontal", &radial),
        ("ellipsoid gradient", &ellip),
    ];
    for (label, nf) in variants {
        let ba = build(&tips_a, -4.0, nf);
        let bb = build(&tips_b, 4.0, nf);
        println!(
            "bottle {label:25}: aa {} bb {} ab {} ba {}   normals a {:?}",
            qv(&ba, &s, &pa),
            qv(&bb, &s, &pb),
            qv(&ba, &s, &pb),
            qv(&bb, &s, &pa),
            ba.iter()
                .map(|c| format!("{:.3?}", c.inward_normal.as_slice()))
                .collect::<Vec<_>>()
        );
    }
}

/// Every tangent basis gives a Q between the exact cone with μ and the exact cone with the
/// l = 10 cone's inscribed radius μ cos(π/10) (the polyhedral cone lies between the two).
/// The upper bound is below the paper's 0.8322 / 0.8321, so no choice of fingertip tangents
/// reproduces the printed Q of the optimal grasps.
#[test]
fn no_tangent_basis_can_reach_the_printed_bulb_values() {
    let exact = QualitySettings {
        model: ContactModel::ExactCone,
        ..paper_settings()
    };
    let shrink = |g: Vec<GraspContact>| -> Vec<GraspContact> {
        g.into_iter()
            .map(|mut c| {
                c.mu *= (std::f64::consts::PI / 10.0).cos();
                c
            })
            .collect()
    };
    let (wa, wb) = (bulb_task(1.0), bulb_task(-1.0));
    let bounds = [
        (
            value(&bulb_grasp_a(), &exact, &wa),
            value(&shrink(bulb_grasp_a()), &exact, &wa),
            0.8322,
        ),
        (
            value(&bulb_grasp_b(), &exact, &wb),
            value(&shrink(bulb_grasp_b()), &exact, &wb),
            0.8321,
        ),
        (
            value(&bulb_grasp_a(), &exact, &wb),
            value(&shrink(bulb_grasp_a()), &exact, &wb),
            1.1020,
        ),
        (
            value(&bulb_grasp_b(), &exact, &wa),
            value(&shrink(bulb_grasp_b()), &exact, &wa),
            1.1022,
        ),
    ];
    for (lo, hi, paper) in bounds {
        println!("any basis: Q in [{lo:.6}, {hi:.6}], paper {paper}");
        assert!(lo <= hi);
    }
    assert!(bounds[0].1 < 0.8322 && bounds[1].1 < 0.8321);
}

/// The fingertip centres from the hand's kinematics (Section 5, L = 60, R = 10, h = 30,
/// β = 0.0614π, φ = 4, θ = π/2 or π/6) give the normal as the direction from the centre
/// to the printed contact point (the paper's −ẑ_i). The centres lie 6.18 mm (tip 1) and
/// 4.58 mm (tips 2, 3) from the printed points instead of r = 5 mm.
#[test]
fn bottle_with_normals_from_the_fingertip_centres() {
    let s = paper_settings();
    let tips_a = [
        [11.326, 0.0, -18.576],
        [-11.179, -15.777, -18.567],
        [-11.178, 15.778, -18.567],
    ];
    let tips_b = [
        [11.177, 15.779, -18.567],
        [11.177, -15.779, -18.567],
        [-11.326, 0.0, -18.576],
    ];
    let (l, rr, h, beta) = (60.0_f64, 10.0, 30.0, 0.0614 * std::f64::consts::PI);
    let build = |tips: &[[f64; 3]; 3], psi: f64, theta: f64| -> Vec<GraspContact> {
        let rp = Vector3::new(4.0 * psi.cos(), 4.0 * psi.sin(), 10.0);
        let (n, o, t) = (
            Vector3::new(0.0, 0.0, -1.0),
            Vector3::new(0.0, 1.0, 0.0),
            Vector3::new(1.0, 0.0, 0.0),
        );
        let p_oh = rp - n * h;
        let rot = nalgebra::Matrix3::from_columns(&[o, t, n])
            * nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), theta).into_inner();
        let mut g: Vec<GraspContact> = (0..3)
            .map(|i| {
                let a = 2.0 * std::f64::consts::PI * i as f64 / 3.0;
                let rad = l * beta.sin() + rr;
                let centre =
                    p_oh + rot * Vector3::new(rad * a.cos(), rad * a.sin(), l * beta.cos());
                let tip = tips
                    .iter()
                    .map(|x| Vector3::from(*x))
                    .min_by(|x, y| (x - centre).norm().total_cmp(&(y - centre).norm()))
                    .unwrap();
                contact(tip.into(), tip - centre)
            })
            .collect();
        g.push(palm(
            [rp.x, rp.y, 10.0],
            [0.0, 0.0, -1.0],
            [0.0, 1.0, 0.0],
            [1.0, 0.0, 0.0],
        ));
        g
    };
    let ga = build(&tips_a, std::f64::consts::PI, std::f64::consts::FRAC_PI_2);
    let gb = build(&tips_b, 0.0, std::f64::consts::FRAC_PI_6);
    let (pa, pb) = (bottle_task(true), bottle_task(false));
    let v = [
        value(&ga, &s, &pa),
        value(&gb, &s, &pb),
        value(&ga, &s, &pb),
        value(&gb, &s, &pa),
    ];
    println!("bottle, normals from fingertip centres: aa {:.6} bb {:.6} ab {:.6} ba {:.6}; normals a {:?}", v[0], v[1], v[2], v[3], ga.iter().map(|c| format!("{:.4?}", c.inward_normal.as_slice())).collect::<Vec<_>>());
    let want = [0.945081, 0.945053, 1.275520, 1.275514];
    for (o, w) in v.iter().zip(want) {
        assert!((o - w).abs() < PIN, "{v:?}");
    }
}
