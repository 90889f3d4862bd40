//! `grasplan quality`: Q of one grasp of a scene, or of any contact set, under every task.

use super::text::placement_text;
use crate::{emit_json, load, thread_pool, Common, Failure, Outcome};
use grasplan::files::contacts::load_contacts;
use grasplan::hand::placement::Patch;
use grasplan::plan::evaluate::{
    evaluate_contacts, ContactClassical, GraspQuality, QualityReport, QualityUnits, TaskQuality,
    TorqueScale, QUALITY_SCHEMA,
};
use grasplan::plan::report::grasp_report;
use grasplan::plan::{grasp_contacts, quality_settings, search_scene, search_sets};
use grasplan::quality::classical::default_torque_scale;
use grasplan::quality::QualitySettings;
use std::fmt::Write;
use std::path::Path;

fn input(msg: impl Into<String>) -> Failure {
    Failure::Input(anyhow::anyhow!(msg.into()))
}

fn failed(e: grasplan::plan::PlanError) -> Failure {
    crate::classify(anyhow::Error::from(e))
}

fn quality_line(t: &TaskQuality) -> String {
    match (&t.q, &t.critical, &t.first_failing) {
        (Some(q), Some(c), _) => format!(
            "  task {:<10} Q = {q:.4} (critical sample k = {})",
            t.task, c.index
        ),
        (_, _, Some(f)) => format!(
            "  task {:<10} cannot hold: sample k = {} cannot be equilibrated",
            t.task, f.index
        ),
        _ => format!("  task {:<10} (no result)", t.task),
    }
}

fn classical_text(m: &ContactClassical, unit: &str) -> String {
    let line = super::text::classical_line(&grasplan::plan::report::ClassicalGraspReport {
        grasp: 0,
        force_closure: m.force_closure,
        force_closure_margin: m.force_closure_margin,
        eps_l1: m.eps_l1,
        eps_linf: m.eps_linf,
        gws_volume: m.gws_volume,
    });
    format!("  classical  {line} (ρ = {:.4} {unit})", m.torque_scale)
}

/// A parsed `--placement`: the set name and the three parameters by name.
type PlacementArg = (Option<String>, Vec<(String, f64)>);

/// Parses `phi=0,psi=180,theta=0` or `elevation=0,azimuth=90,theta=0` (optionally
/// `set=NAME`).
fn parse_placement(text: &str) -> Result<PlacementArg, Failure> {
    let mut set = None;
    let mut vals = Vec::new();
    for item in text.split(',') {
        let (k, v) = item
            .split_once('=')
            .ok_or_else(|| input(format!("--placement: `{item}` is not name=value")))?;
        let k = k.trim();
        if k == "set" {
            set = Some(v.trim().to_string());
            continue;
        }
        if !["phi", "psi", "elevation", "azimuth", "theta"].contains(&k) {
            return Err(input(format!(
                "--placement: unknown parameter `{k}` (phi, psi, elevation, azimuth, theta, set)"
            )));
        }
        let x: f64 = v
            .trim()
            .parse()
            .map_err(|_| input(format!("--placement: `{v}` is not a number")))?;
        vals.push((k.to_string(), x));
    }
    Ok((set, vals))
}

/// Runs the command.
pub fn run(
    scene: Option<&Path>,
    grasp: Option<usize>,
    placement: Option<&str>,
    contacts: Option<&Path>,
    common: &Common,
    torque_scale: Option<f64>,
) -> Result<Outcome, Failure> {
    let pool = thread_pool(common)?;
    let mut text = String::new();
    let mut any_cannot_hold = false;
    let value = if let Some(cpath) = contacts {
        let set = load_contacts(cpath)?;
        let mut tasks = set.tasks.clone();
        let mut rho = torque_scale.map_or(TorqueScale::OfContacts, TorqueScale::Given);
        if let Some(sp) = scene {
            let sc = load(sp, common)?;
            let k = sc.problem.length_unit.to(set.length_unit);
            tasks.extend(sc.problem.tasks.iter().map(|t| t.scaled_lengths(k)));
            if torque_scale.is_none() {
                rho = TorqueScale::OfObject(
                    default_torque_scale(&sc.problem.object)
                        .map_err(|e| Failure::Other(e.into()))?
                        * k,
                );
            }
        }
        if tasks.is_empty() {
            return Err(input(format!(
                "{}: no task: add `[[task]]` entries or give a scene",
                cpath.display()
            )));
        }
        let settings = QualitySettings {
            model: set.model,
            tangent_basis: set.tangent_basis,
            record_sigmas: false,
            parallel: true,
        };
        let r = pool
            .install(|| evaluate_contacts(&set.contacts, &settings, &tasks, rho))
            .map_err(failed)?;
        let _ = writeln!(
            text,
            "contacts   {} ({} contacts)",
            cpath.display(),
            set.contacts.len()
        );
        let _ = writeln!(
            text,
            "{}",
            classical_text(&r.classical, set.length_unit.symbol())
        );
        for t in &r.tasks {
            let _ = writeln!(text, "{}", quality_line(t));
        }
        any_cannot_hold |= r.any_cannot_hold();
        QualityReport {
            schema: QUALITY_SCHEMA.to_string(),
            contacts: Some(cpath.display().to_string()),
            scene: None,
            units: QualityUnits {
                length: set.length_unit.symbol().to_string(),
                angle: None,
                force: "N".to_string(),
            },
            contact_set: Some(r),
            grasps: None,
        }
    } else {
        let sp = scene.ok_or_else(|| {
            input("give a scene (with --grasp or --placement) or --contacts FILE")
        })?;
        let sc = load(sp, common)?;
        let rho = match torque_scale {
            Some(r) => TorqueScale::Given(r),
            None => TorqueScale::OfObject(
                default_torque_scale(&sc.problem.object).map_err(|e| Failure::Other(e.into()))?,
            ),
        };
        let search = match (grasp, placement) {
            (Some(_), None) => pool
                .install(|| search_scene(&sc.problem, &grasplan::plan::Silent))
                .map_err(|e| {
                    Failure::Input(anyhow::Error::from(e).context(sp.display().to_string()))
                })?,
            (None, Some(p)) => {
                let (set_name, vals) = parse_placement(p)?;
                let base = match &set_name {
                    Some(n) => sc
                        .problem
                        .placement_sets
                        .iter()
                        .find(|s| &s.name == n)
                        .ok_or_else(|| input(format!("--placement: no placement set `{n}`")))?,
                    None => &sc.problem.placement_sets[0],
                };
                // φ is an angle on a sphere patch and a length (already in scene units) on a disc.
                let angle = sc.angle_unit.radians();
                let (names, phi_scale) = match base.patch {
                    Patch::Sphere { .. } => (["phi", "psi", "theta"], angle),
                    Patch::Disc { .. } => (["phi", "psi", "theta"], 1.0),
                    Patch::Approach { .. } => (["elevation", "azimuth", "theta"], angle),
                    // The pose's index, a number.
                    Patch::Poses { .. } => (["pose", "", "theta"], 1.0),
                };
                if let Some((k, _)) = vals
                    .iter()
                    .find(|(k, _)| k.is_empty() || !names.contains(&k.as_str()))
                {
                    let takes: Vec<&str> =
                        names.iter().copied().filter(|n| !n.is_empty()).collect();
                    return Err(input(format!(
                        "--placement: set `{}` takes {}, not `{k}`",
                        base.name,
                        takes.join(", ")
                    )));
                }
                let v = |i: usize, s: f64| -> Result<f64, Failure> {
                    if names[i].is_empty() {
                        return Ok(0.0);
                    }
                    let x = vals
                        .iter()
                        .rev()
                        .find(|(k, _)| k == names[i])
                        .map(|(_, x)| *x)
                        .ok_or_else(|| input(format!("--placement: `{}` is missing", names[i])))?;
                    Ok(x * s)
                };
                let one = base.at([v(0, phi_scale)?, v(1, angle)?, v(2, angle)?]);
                pool.install(|| {
                    search_sets(
                        &sc.problem,
                        std::slice::from_ref(&one),
                        &grasplan::plan::Silent,
                    )
                })
                .map_err(|e| {
                    Failure::Input(anyhow::Error::from(e).context(sp.display().to_string()))
                })?
            }
            _ => {
                return Err(input(
                    "give exactly one of --grasp ID and --placement PARAMS",
                ))
            }
        };
        let ids: Vec<usize> = match grasp {
            Some(id) if id < search.grasps.len() => vec![id],
            Some(id) => {
                return Err(input(format!(
                    "--grasp {id}: the scene has {} feasible grasps (ids 0..{})",
                    search.grasps.len(),
                    search.grasps.len().saturating_sub(1)
                )))
            }
            None => (0..search.grasps.len()).collect(),
        };
        if ids.is_empty() {
            let _ = writeln!(text, "no feasible grasp at this placement");
        }
        let settings = quality_settings(&sc.problem.contact);
        let mut grasps = Vec::new();
        for id in ids {
            let g = &search.grasps[id];
            let gr = grasp_report(&sc.problem, &search, id, g);
            let contacts =
                grasp_contacts(g, &sc.problem.contact).map_err(|e| Failure::Other(e.into()))?;
            let r = pool
                .install(|| evaluate_contacts(&contacts, &settings, &sc.problem.tasks, rho))
                .map_err(failed)?;
            let _ = writeln!(text, "grasp {id}   {}", placement_text(&sc.problem, &gr));
            for t in &r.tasks {
                let _ = writeln!(text, "{}", quality_line(t));
            }
            any_cannot_hold |= r.any_cannot_hold();
            let _ = writeln!(
                text,
                "{}",
                classical_text(&r.classical, sc.problem.length_unit.symbol())
            );
            grasps.push(GraspQuality {
                grasp: gr,
                quality: r,
            });
        }
        let empty = grasps.is_empty();
        let value = QualityReport {
            schema: QUALITY_SCHEMA.to_string(),
            contacts: None,
            scene: Some(sc.problem.name.clone()),
            units: QualityUnits {
                length: sc.problem.length_unit.symbol().to_string(),
                angle: Some("rad".to_string()),
                force: "N".to_string(),
            },
            contact_set: None,
            grasps: Some(grasps),
        };
        if empty {
            emit_json(common, &value)?;
            if !common.json {
                crate::print_out(&text)?;
            }
            return Ok(Outcome::Empty);
        }
        value
    };
    emit_json(common, &value)?;
    if !common.json {
        crate::print_out(&text)?;
    }
    Ok(if any_cannot_hold {
        Outcome::Empty
    } else {
        Outcome::Found
    })
}
