//! Reproduction of Examples 1 and 2 (paper Section 5) with the printed optimal contacts, and
//! the alternative readings examined in `REPRODUCTION.md` (section 2). Every value the
//! document prints is asserted to its printed digits, within half a unit of the last one
//! (they are LP optima, reproducible to ~1e-12).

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

/// Asserts that `value` rounds to `printed`, the digits REPRODUCTION.md prints: within half
/// a unit of its last digit.
fn assert_printed(value: f64, printed: &str, what: &str) {
    let want: f64 = printed.parse().unwrap();
    let decimals = printed.split('.').nth(1).map_or(0, str::len);
    let half_unit = 0.5 * 10f64.powi(-(decimals as i32));
    assert!(
        (value - want).abs() <= half_unit * (1.0 + 1e-9),
        "{what}: {value} does not round to the printed {printed}"
    );
}

/// Asserts the four values aa, bb, ab, ba of a row of REPRODUCTION.md's tables.
fn assert_row(label: &str, ours: [f64; 4], printed: [&str; 4]) {
    println!(
        "{label:45} aa {:.6} bb {:.6} ab {:.6} ba {:.6}",
        ours[0], ours[1], ours[2], ours[3]
    );
    for ((v, p), name) in ours.iter().zip(printed).zip(["aa", "bb", "ab", "ba"]) {
        assert_printed(*v, p, &format!("{label}, {name}"));
    }
}

/// aa, bb, ab, ba: each grasp under its own task and under the other one.
fn four(
    ga: &[GraspContact],
    gb: &[GraspContact],
    s: &QualitySettings,
    wa: &Task,
    wb: &Task,
) -> [f64; 4] {
    [
        value(ga, s, wa),
        value(gb, s, wb),
        value(ga, s, wb),
        value(gb, s, wa),
    ]
}

/// The moment rows of every sample of `t` scaled by `k`.
fn moments_scaled(t: &Task, k: f64) -> Task {
    t.map_wrenches(|w| {
        let mut w = *w;
        w.fixed_rows_mut::<3>(3).scale_mut(k);
        w
    })
}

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
    let ours = four(&ga, &gb, &s, &wa, &wb);
    assert_row(
        "stated model",
        ours,
        ["0.776561", "0.770591", "1.097611", "1.103172"],
    );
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
    let ours = four(&ga, &gb, &s, &wa, &wb);
    assert_row(
        "bottle, face normals",
        ours,
        ["2.014966", "2.014818", "2.593362", "2.593167"],
    );
    assert!(ours[0] < ours[3] && ours[1] < ours[2]);
}

/// Our Q is the LP optimum: the paper's dual (31) over all 14 640 Minkowski-sum points,
/// solved independently by clarabel, gives the same σ_min at the critical samples, to 1e-9
/// relative, for all four values of the table (REPRODUCTION.md, section 2).
#[test]
fn dual_31_confirms_our_bulb_values_at_the_critical_samples() {
    let s = paper_settings();
    // (grasp, task, k̂, σ at k̂ to the digits REPRODUCTION.md prints)
    for (g, t, k_hat, printed) in [
        (bulb_grasp_a(), bulb_task(1.0), 179, "0.776560702"),
        (bulb_grasp_b(), bulb_task(-1.0), 197, "0.770591162"),
        (bulb_grasp_a(), bulb_task(-1.0), 121, "1.097611464"),
        (bulb_grasp_b(), bulb_task(1.0), 420, "1.103172199"),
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
        assert!(
            (d - qv).abs() <= 1e-9 * qv,
            "k̂ = {critical_index}: {qv} vs {d}"
        );
        assert_eq!(critical_index, k_hat);
        assert_printed(qv, printed, "σ_min at k̂");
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
    // REPRODUCTION.md: 500 solves, 1 cold, 460 warm starts with zero pivots, 46 pivots.
    assert_eq!(c.solves, 500);
    assert_eq!(c.cold, 1);
    assert_eq!((c.warm_zero_pivot, c.pivots), (460, 46), "{c:?}");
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

/// REPRODUCTION.md, section 2, "Alternative readings tried": every row, to its printed digits.
#[test]
fn alternative_readings_of_example_1_table() {
    let s = paper_settings();
    let ga = bulb_grasp_a();
    let gb = bulb_grasp_b();
    let (wa, wb) = (bulb_task(1.0), bulb_task(-1.0));
    let stated = four(&ga, &gb, &s, &wa, &wb);
    assert_row(
        "stated model",
        stated,
        ["0.776561", "0.770591", "1.097611", "1.103172"],
    );
    // t_k = (k+1)T/K gives the same sample set (the task is 5 s periodic): the same Q.
    let later = four(&ga, &gb, &s, &shifted(1.0), &shifted(-1.0));
    for (x, y) in later.iter().zip(stated) {
        assert!(
            (x - y).abs() <= 1e-9 * y,
            "t_k = (k+1)T/K: {later:?} vs {stated:?}"
        );
    }
    let neg = |t: &Task| t.map_wrenches(|w| -w);
    let swap = |t: &Task| t.map_wrenches(|w| Wrench::new(w[3], w[4], w[5], w[0], w[1], w[2]));
    assert_row(
        "contacts apply +w_ext",
        four(&ga, &gb, &s, &neg(&wa), &neg(&wb)),
        ["1.103327", "1.096582", "0.767311", "0.776029"],
    );
    for (k, printed) in [
        (1e-3, ["0.775612", "0.766329", "1.096502", "1.102156"]),
        (10.0, ["0.810167", "0.809390", "1.107607", "1.119390"]),
        (1e3, ["9.376513", "9.414331", "9.880720", "9.895687"]),
        (15.0, ["0.834895", "0.834598", "1.113891", "1.148191"]),
    ] {
        let (ma, mb) = (moments_scaled(&wa, k), moments_scaled(&wb, k));
        assert_row(
            &format!("moments x{k}"),
            four(&ga, &gb, &s, &ma, &mb),
            printed,
        );
    }
    // ×15 is the scale of the scan 2…30 whose aa and bb come closest to the paper's.
    let paper = |v: [f64; 4]| (v[0] - 0.8322).abs().max((v[1] - 0.8321).abs());
    let closest = [2.0, 5.0, 8.0, 12.0, 15.0, 20.0, 30.0]
        .into_iter()
        .min_by(|&x, &y| {
            let q = |k| {
                let (ma, mb) = (moments_scaled(&wa, k), moments_scaled(&wb, k));
                paper([value(&ga, &s, &ma), value(&gb, &s, &mb), 0.0, 0.0])
            };
            q(x).total_cmp(&q(y))
        })
        .unwrap();
    assert_eq!(closest, 15.0);
    assert_row(
        "components read as [m; f]",
        four(&ga, &gb, &s, &swap(&wa), &swap(&wb)),
        ["0.165486", "0.157671", "0.157671", "0.165486"],
    );
    // The fingertips' edges rotated by π/10, their o and t swapped, or rotated by π/2: one
    // cone (10 edges π/5 apart, each map takes the edge set to itself shifted by half a step
    // or a whole number of steps).
    let rotated = [
        (std::f64::consts::PI / 10.0, false),
        (0.0, true),
        (std::f64::consts::FRAC_PI_2, false),
    ]
    .map(|(angle, swap)| {
        four(
            &rot_tangents(&ga, angle, swap, true),
            &rot_tangents(&gb, angle, swap, true),
            &s,
            &wa,
            &wb,
        )
    });
    for r in &rotated[1..] {
        for (x, y) in r.iter().zip(rotated[0]) {
            assert!((x - y).abs() <= 1e-9 * y, "{rotated:?}");
        }
    }
    assert_row(
        "fingertip edges rotated by pi/10",
        rotated[0],
        ["0.778291", "0.767712", "1.095069", "1.100886"],
    );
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
    assert_row(
        "Centroid basis (palm too)",
        four(&strip(&ga), &strip(&gb), &cen, &wa, &wb),
        ["0.772250", "0.765504", "1.096327", "1.102145"],
    );
    let frictionless_palm = |g: &[GraspContact]| {
        let mut g = g.to_vec();
        g[3].mu = 0.0;
        g
    };
    assert_row(
        "palm frictionless",
        four(
            &frictionless_palm(&ga),
            &frictionless_palm(&gb),
            &s,
            &wa,
            &wb,
        ),
        ["0.776561", "0.770591", "1.200165", "1.214093"],
    );
    // Moments about the palm point of each grasp.
    let about_palm = |g: &[GraspContact], t: &Task| {
        let r = g[3].position.coords;
        t.map_wrenches(move |w| {
            let f = Vector3::new(w[0], w[1], w[2]);
            let m = Vector3::new(w[3], w[4], w[5]) + r.cross(&f);
            Wrench::new(f.x, f.y, f.z, m.x, m.y, m.z)
        })
    };
    assert_row(
        "moments about the palm point",
        [
            value(&ga, &s, &about_palm(&ga, &wa)),
            value(&gb, &s, &about_palm(&gb, &wb)),
            value(&ga, &s, &about_palm(&ga, &wb)),
            value(&gb, &s, &about_palm(&gb, &wa)),
        ],
        ["1.086538", "1.077157", "1.124636", "1.121898"],
    );
    for (l, printed) in [
        (4, ["0.8352", "0.8321", "1.1022", "1.1089"]),
        (6, ["0.7976", "0.7926", "1.1019", "1.1069"]),
        (8, ["0.7810", "0.7729", "1.0965", "1.1033"]),
        (12, ["0.7752", "0.7655", "1.0950", "1.1009"]),
        (20, ["0.7697", "0.7635", "1.0945", "1.0998"]),
    ] {
        let sl = QualitySettings {
            model: ContactModel::LinearizedFriction { edges: l },
            ..s
        };
        assert_row(&format!("l = {l}"), four(&ga, &gb, &sl, &wa, &wb), printed);
    }
    // A uniform μ for every contact, scanned over 0.10…0.19: μ = 0.16 comes closest.
    let with_mu = |g: &[GraspContact], mu: f64| {
        g.iter()
            .map(|c| {
                let mut c = c.clone();
                c.mu = mu;
                c
            })
            .collect::<Vec<_>>()
    };
    let scan: Vec<(f64, [f64; 4])> = (10..=19)
        .map(|i| {
            let mu = i as f64 / 100.0;
            (mu, four(&with_mu(&ga, mu), &with_mu(&gb, mu), &s, &wa, &wb))
        })
        .collect();
    let (mu, best) = scan
        .iter()
        .min_by(|x, y| paper(x.1).total_cmp(&paper(y.1)))
        .unwrap();
    assert!((mu - 0.16).abs() < 1e-12, "closest μ {mu}");
    assert_row(
        "uniform mu = 0.16",
        *best,
        ["0.8372", "0.8285", "1.1111", "1.1175"],
    );
}

/// REPRODUCTION.md, section 2, "Where the printed fingertip points lie": the printed
/// fingertip points of Example 2 are on neither E nor H rounded by r0.
#[test]
fn the_printed_bottle_points_lie_on_neither_e_nor_the_rounded_hexahedron() {
    let (r1, r2, r3) = (
        Vector3::new(11.326, 0.0, -18.576),
        Vector3::new(-11.179, -15.777, -18.567),
        Vector3::new(-11.178, 15.778, -18.567),
    );
    // E: x²/a² + y²/a² + z²/b² = 1 with a = 10, b = 20, cut at |z| ≤ b sin(π/6) = 10.
    let e = |r: Vector3| (r.x * r.x + r.y * r.y) / 100.0 + r.z * r.z / 400.0;
    assert_printed(e(r1), "2.15", "E's equation at r1");
    assert_printed(e(r2), "4.60", "E's equation at r2");
    assert_printed(e(r3), "4.60", "E's equation at r3");
    for r in [r1, r2, r3] {
        assert!(r.z.abs() > 20.0 * (std::f64::consts::PI / 6.0).sin());
    }
    // Signed distances to the unrounded hexahedron's face planes (positive outside).
    let faces = hexahedron_faces();
    let outside = |r: Vector3, normal: Vector3| {
        let (n, d) = faces
            .iter()
            .max_by(|a, b| a.0.dot(&normal).total_cmp(&b.0.dot(&normal)))
            .unwrap();
        n.dot(&r) - d
    };
    let farthest = |r: Vector3| {
        faces
            .iter()
            .map(|(n, d)| n.dot(&r) - d)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    // r1: 0.018 mm outside the +x face, its farthest; 2 mm would be on H rounded by r0.
    assert_printed(outside(r1, Vector3::x()), "0.018", "r1 outside +x");
    assert_eq!(farthest(r1), outside(r1, Vector3::x()));
    // r2, r3: 0.466 mm outside the ∓y faces, 0.13 mm inside the −x face's plane.
    assert_printed(outside(r2, -Vector3::y()), "0.466", "r2 outside −y");
    assert_printed(outside(r3, Vector3::y()), "0.467", "r3 outside +y");
    assert_printed(-outside(r2, -Vector3::x()), "0.13", "r2 inside −x");
    assert_printed(-outside(r3, -Vector3::x()), "0.13", "r3 inside −x");
    for r in [r1, r2, r3] {
        assert!(farthest(r) < 0.5, "not on H rounded by r0 = 2");
    }
}

/// REPRODUCTION.md, section 2: Q of the printed bottle grasps under the other readings of
/// the fingertip normals (aa / ab), and with the exact cones and face normals.
#[test]
fn bottle_q_under_other_normal_readings() {
    let s = paper_settings();
    let tips_a = [
        [11.326, 0.0, -18.576],
        [-11.179, -15.777, -18.567],
        [-11.178, 15.778, -18.567],
    ];
    let faces = hexahedron_faces();
    let build = |normal: &NormalRule<'_>| {
        let mut g: Vec<GraspContact> = tips_a.iter().map(|r| contact(*r, normal(*r))).collect();
        g.push(palm(
            [-4.0, 0.0, 10.0],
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
    let variants: [(&str, &NormalRule<'_>, [&str; 2]); 4] = [
        ("x faces for tips 2, 3", &xface, ["1.1236", "1.0692"]),
        ("edge bisector", &bisect, ["0.7829", "1.0721"]),
        ("horizontal radial", &radial, ["1.1822", "1.5955"]),
        ("ellipsoid gradient", &ellip, ["0.5766", "0.5859"]),
    ];
    for (label, nf, printed) in variants {
        let g = build(nf);
        let (aa, ab) = (value(&g, &s, &pa), value(&g, &s, &pb));
        println!("bottle, {label:25}: aa {aa:.6} ab {ab:.6}");
        assert_printed(aa, printed[0], label);
        assert_printed(ab, printed[1], label);
    }
    let exact = QualitySettings {
        model: ContactModel::ExactCone,
        ..s
    };
    let g = bottle_grasp_a();
    assert_printed(value(&g, &exact, &pa), "1.9211", "exact cones, aa");
    assert_printed(value(&g, &exact, &pb), "2.4941", "exact cones, ab");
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
    // REPRODUCTION.md: the intervals, the two optima's below the paper's values, Q(Ĝᵇ, wᵃ)'s
    // containing 1.1022 and Q(Ĝᵃ, wᵇ)'s not containing 1.1020.
    let printed = [
        ["0.766954", "0.781979"],
        ["0.760261", "0.773861"],
        ["1.0943", "1.0977"],
        ["1.0996", "1.1033"],
    ];
    for ((lo, hi, paper), [p_lo, p_hi]) in bounds.iter().zip(printed) {
        println!("any basis: Q in [{lo:.6}, {hi:.6}], paper {paper}");
        assert!(lo <= hi);
        assert_printed(*lo, p_lo, "lower bound");
        assert_printed(*hi, p_hi, "upper bound");
    }
    assert!(bounds[0].1 < 0.8322 && bounds[1].1 < 0.8321);
    assert!(bounds[3].0 <= 1.1022 && 1.1022 <= bounds[3].1);
    assert!(!(bounds[2].0 <= 1.1020 && 1.1020 <= bounds[2].1));
    // The l = 10 Q of each lies in its interval.
    let s = paper_settings();
    let l10 = four(&bulb_grasp_a(), &bulb_grasp_b(), &s, &wa, &wb);
    for ((lo, hi, _), v) in bounds.iter().zip(l10) {
        assert!(*lo <= v && v <= *hi, "{lo} <= {v} <= {hi}");
    }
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
                // REPRODUCTION.md: 6.18 mm (tip 1) and 4.58 mm (tips 2, 3) instead of r = 5.
                // (Tip 1 is the one on the x axis.)
                let printed = if tip.y == 0.0 { "6.18" } else { "4.58" };
                assert_printed((tip - centre).norm(), printed, "fingertip centre to point");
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
    let v = four(&ga, &gb, &s, &pa, &pb);
    assert_row(
        "bottle, normals from the fingertip centres",
        v,
        ["0.945081", "0.945053", "1.275520", "1.275514"],
    );
    // Tips 2, 3 press along (0.78, ±0.62, 0.07): on the rounded vertical edges.
    for (c, printed) in ga[1..3]
        .iter()
        .zip([["0.78", "0.62", "0.07"], ["0.78", "-0.62", "0.07"]])
    {
        for (k, p) in printed.iter().enumerate() {
            assert_printed(c.inward_normal[k], p, "normal of tips 2, 3");
        }
    }
    // The pattern aa = bb, ab = ba and the ratio ab/aa 1.3496 (the paper's 1.3532).
    assert!((v[0] - v[1]).abs() < 1e-4 && (v[2] - v[3]).abs() < 1e-4);
    assert_printed(v[2] / v[0], "1.3496", "ab / aa");
}
