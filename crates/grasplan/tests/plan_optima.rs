//! The bundled scenes' optima that REPRODUCTION.md reports and no other test pins: the bulb
//! with the exact cone, the bottle's pipeline, and the approach examples (the bulb's and the
//! mug's). Each optimum's placement and Q are pinned, and Q is backed by an independent
//! computation: clarabel's solve (`quality::reference`) of σ_min at every sample of the task
//! for the optimum's contacts gives Q at the critical sample, and no sample exceeds it.

use grasplan::contact::{contact_frames, wrench_generators, ContactModel};
use grasplan::files::scene::{load_scene, Scene, SceneOverrides};
use grasplan::plan::{grasp_contacts, PlanResult, Planner};
use grasplan::quality::reference::{sigma_min_exact_cone, sigma_min_lp};
use grasplan::quality::SigmaMin;
use std::path::Path;

/// Agreement of clarabel (an interior-point method, tolerances 1e-10 on the scaled problem)
/// with our σ, relative.
const REFERENCE_TOL: f64 = 1e-7;

fn scene(name: &str, overrides: SceneOverrides) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name);
    load_scene(&path, &overrides).unwrap()
}

/// One task's optimum as REPRODUCTION.md states it: the placement's parameters (degrees
/// for angles, the scene's length unit for lengths) and Q, each to its printed digits.
struct Expected {
    params: [(&'static str, &'static str); 3],
    q: &'static str,
}

fn assert_printed(value: f64, printed: &str, what: &str) {
    let want: f64 = printed.parse().unwrap();
    let decimals = printed.split('.').nth(1).map_or(0, str::len);
    let half_unit = 0.5 * 10f64.powi(-(decimals as i32));
    assert!(
        (value - want).abs() <= half_unit * (1.0 + 1e-9),
        "{what}: {value} does not round to {printed}"
    );
}

/// Plans `scene`, checks each task's optimum against `expected` and backs its Q by the
/// reference solves.
fn check(scene: &Scene, expected: &[Expected]) -> PlanResult {
    let r = Planner::default()
        .plan(&scene.problem)
        .map(|p| p.result)
        .unwrap();
    assert_eq!(r.tasks.len(), expected.len());
    for ((task, result), want) in scene.problem.tasks.iter().zip(&r.tasks).zip(expected) {
        let what = format!("{}, task {}", scene.problem.name, task.name());
        let opt = result.optimum.as_ref().unwrap();
        let grasp = &r.search.grasps[opt.grasp];
        let placement = &r.search.placements[grasp.placement];
        eprintln!(
            "{what}: {:?}, Q = {:.9}, k̂ = {}",
            placement.params.map(|(n, v)| (n, v.to_degrees())),
            opt.q,
            opt.critical_index
        );
        for ((name, value), (want_name, printed)) in placement.params.iter().zip(want.params) {
            assert_eq!(*name, want_name, "{what}");
            let shown = if *name == "phi" && scene.problem.name == "bottle" {
                *value // the bottle's disc radius φ, in mm
            } else {
                value.to_degrees()
            };
            assert_printed(shown, printed, &format!("{what}, {name}"));
        }
        assert_printed(opt.q, want.q, &format!("{what}, Q"));

        // The reference: σ_min at every sample by clarabel, for the optimum's contacts.
        let contacts = grasp_contacts(grasp, &scene.problem.contact).unwrap();
        let basis = scene.problem.contact.tangent_basis;
        let sigma = |b| match scene.problem.contact.model {
            ContactModel::ExactCone => {
                let frames = contact_frames(&contacts, basis).unwrap();
                sigma_min_exact_cone(&contacts, &frames, &b).unwrap()
            }
            model => {
                let gen = wrench_generators(&contacts, &model, basis).unwrap();
                sigma_min_lp(&gen, &b).unwrap()
            }
        };
        let sigmas: Vec<f64> = task
            .samples()
            .iter()
            .map(|s| match sigma(-s.wrench) {
                SigmaMin::Equilibrated { sigma } => sigma,
                SigmaMin::CannotEquilibrate => panic!("{what}: the optimum cannot hold a sample"),
            })
            .collect();
        let at_critical = sigmas[opt.critical_index];
        assert!(
            (at_critical - opt.q).abs() <= REFERENCE_TOL * opt.q,
            "{what}: Q {} vs the reference's σ {at_critical} at k̂ = {}",
            opt.q,
            opt.critical_index
        );
        let (k_max, max) = sigmas
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .unwrap();
        assert!(
            *max <= opt.q * (1.0 + REFERENCE_TOL),
            "{what}: sample {k_max} needs σ = {max} > Q = {}",
            opt.q
        );
    }
    r
}

/// `plan examples/bulb.toml --cone exact`: the paper's placements, Q 0.7670 and 0.7603
/// (REPRODUCTION.md, sections 2 and 3).
#[test]
fn bulb_exact_cone_optima_are_the_papers_placements_and_the_reference_q() {
    let s = scene(
        "bulb.toml",
        SceneOverrides {
            model: Some(ContactModel::ExactCone),
            ..SceneOverrides::default()
        },
    );
    check(
        &s,
        &[
            Expected {
                params: [("phi", "0"), ("psi", "180"), ("theta", "0")],
                q: "0.7670",
            },
            Expected {
                params: [("phi", "0"), ("psi", "0"), ("theta", "0")],
                q: "0.7603",
            },
        ],
    );
}

/// `plan examples/bottle.toml`: φ = 6, ψ = π, θ = π/2 and φ = 6, ψ = 0, θ = π/6, Q = 0.7000
/// for both, and the cross table's 0.9275 (REPRODUCTION.md, section 3).
#[test]
fn bottle_pipeline_optima_and_cross_table() {
    let s = scene("bottle.toml", SceneOverrides::default());
    let r = check(
        &s,
        &[
            Expected {
                params: [("phi", "6"), ("psi", "180"), ("theta", "90")],
                q: "0.7000",
            },
            Expected {
                params: [("phi", "6"), ("psi", "0"), ("theta", "30")],
                q: "0.7000",
            },
        ],
    );
    assert_eq!(r.search.grasps.len(), 64);
    let cross = |i: usize, j: usize| r.cross[i][j].as_ref().unwrap().value().unwrap();
    assert_printed(cross(0, 1), "0.9275", "bottle, Q(Ĝᵃ, Wᵇ)");
    assert_printed(cross(1, 0), "0.9275", "bottle, Q(Ĝᵇ, Wᵃ)");
}

/// `plan examples/bulb_approach.toml`: REPRODUCTION.md, section 4.
#[test]
fn bulb_approach_optima() {
    let s = scene("bulb_approach.toml", SceneOverrides::default());
    let r = check(
        &s,
        &[
            Expected {
                params: [
                    ("elevation", "13.30"),
                    ("azimuth", "185.30"),
                    ("theta", "0"),
                ],
                q: "0.8180",
            },
            Expected {
                params: [
                    ("elevation", "-14.48"),
                    ("azimuth", "245.48"),
                    ("theta", "105"),
                ],
                q: "0.8125",
            },
        ],
    );
    assert_eq!(r.search.placements.len(), 800);
    assert_eq!(r.search.grasps.len(), 366);
}

/// `plan examples/mug.toml` (33 parts from V-HACD, approach placements, the lift and pour
/// as a motion with the mesh's computed mass properties): elevation 9.11°, azimuth 35.39°,
/// θ = 60°, Q = 0.092119 (REPRODUCTION.md, sections 4 and 5).
#[test]
fn mug_approach_optima() {
    let s = scene("mug.toml", SceneOverrides::default());
    check(
        &s,
        &[Expected {
            params: [("elevation", "9.11"), ("azimuth", "35.39"), ("theta", "60")],
            q: "0.092119",
        }],
    );
}
