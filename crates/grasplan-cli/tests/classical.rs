//! `grasplan plan`'s classical metrics: the optima's with `--classical` (ε∞ only when asked),
//! every grasp ranked with `--rank-by`, and a bad torque scale refused.

use assert_cmd::Command;
use serde_json::Value;
use std::path::{Path, PathBuf};

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name)
}

fn plan_json(args: &[&str]) -> Value {
    let out = Command::cargo_bin("grasplan")
        .unwrap()
        .arg("plan")
        .arg(example("bulb.toml"))
        .arg("--json")
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn the_optima_have_their_classical_metrics_and_eps_linf_only_when_asked() {
    // Without `--classical` (or an option that implies it) the report has none.
    assert!(plan_json(&[]).get("classical").is_none());
    let r = plan_json(&["--classical"]);
    let c = &r["classical"];
    assert_eq!(c["torque_scale_from"], "centroid_to_surface");
    // The bulb's centroid of volume lies on the axis below the sphere's centre; the farthest
    // surface point is on the sphere, so ρ exceeds its radius of 20 mm.
    let rho = c["torque_scale"].as_f64().unwrap();
    assert!(rho > 20.0 && rho < 48.0, "{rho}");
    let mut optima: Vec<u64> = r["tasks"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t["optimum"]["grasp"].as_u64().unwrap())
        .collect();
    optima.sort_unstable();
    optima.dedup();
    let ids: Vec<u64> = c["grasps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|g| g["grasp"].as_u64().unwrap())
        .collect();
    assert_eq!(ids, optima);
    for g in c["grasps"].as_array().unwrap() {
        assert_eq!(g["force_closure"], true);
        assert!(g["eps_l1"].as_f64().unwrap() > 0.0);
        assert!(g["eps_linf"].is_null(), "ε∞ without --eps-linf: {g}");
        assert!(g["gws_volume"].as_f64().unwrap() > 0.0);
    }
    // Cones of 4 edges: 5⁴ = 625 points, within the limit. W₁ ⊂ W∞, so ε∞ ≥ ε₁.
    let r = plan_json(&["--edges", "4", "--eps-linf"]);
    for g in r["classical"]["grasps"].as_array().unwrap() {
        let (l1, linf) = (g["eps_l1"].as_f64().unwrap(), g["eps_linf"].as_f64());
        assert!(linf.is_some_and(|v| v >= l1), "{g}");
    }
}

#[test]
fn rank_by_eps_ranks_every_grasp_and_gives_the_best_ones_q() {
    let r = plan_json(&["--rank-by", "eps"]);
    let c = &r["classical"];
    let n = r["feasible_count"].as_u64().unwrap() as usize;
    let grasps = c["grasps"].as_array().unwrap();
    assert_eq!(grasps.len(), n);
    let rank = &c["rank_by"];
    assert_eq!(rank["metric"], "eps_l1");
    let order: Vec<usize> = rank["order"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap() as usize)
        .collect();
    assert_eq!(order.len(), n);
    let eps = |id: usize| grasps[id]["eps_l1"].as_f64().unwrap();
    assert!(order.windows(2).all(|w| eps(w[0]) >= eps(w[1])));
    let best = rank["grasp"].as_u64().unwrap() as usize;
    assert_eq!(best, order[0]);
    assert_eq!(rank["value"].as_f64().unwrap(), eps(best));
    // Its Q under each task is that of `--all-q`, and no better than the task's optimum.
    let all = plan_json(&["--all-q"]);
    for t in all["tasks"].as_array().unwrap() {
        let name = t["name"].as_str().unwrap();
        let q = rank["q"][name].as_f64().unwrap();
        assert_eq!(q, t["q_by_grasp"][best].as_f64().unwrap());
        assert!(q >= t["optimum"]["q"].as_f64().unwrap());
    }
}

#[test]
fn a_torque_scale_that_is_not_a_positive_length_exits_2() {
    for bad in [
        "--torque-scale=0",
        "--torque-scale=-1",
        "--torque-scale=nan",
        "--torque-scale=inf",
    ] {
        let out = Command::cargo_bin("grasplan")
            .unwrap()
            .arg("plan")
            .arg(example("bulb.toml"))
            .arg(bad)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{bad}");
        assert!(String::from_utf8_lossy(&out.stderr).contains("--torque-scale"));
    }
}
