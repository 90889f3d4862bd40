//! `grasplan quality`: Q of one grasp of a scene, or of any contact set, under every task.

use super::text::placement_text;
use crate::{emit_json, load, thread_pool, Common, Failure, Outcome};
use grasplan::contact::GraspContact;
use grasplan::files::contacts::load_contacts;
use grasplan::hand::placement::Patch;
use grasplan::plan::report::{critical, grasp_report};
use grasplan::plan::{grasp_contacts, quality_settings, search_scene, search_sets};
use grasplan::quality::classical::{
    classical_metrics, default_torque_scale, ClassicalMetrics, ClassicalSettings,
};
use grasplan::quality::{q, Quality, QualitySettings};
use grasplan::task::Task;
use serde_json::json;
use std::fmt::Write;
use std::path::Path;

fn input(msg: impl Into<String>) -> Failure {
    Failure::Input(anyhow::anyhow!(msg.into()))
}

fn quality_json(task: &Task, quality: &Quality) -> serde_json::Value {
    match quality {
        Quality::Holds {
            q, critical_index, ..
        } => {
            json!({"task": task.name(), "holds": true, "q": q, "critical": critical(task, *critical_index)})
        }
        Quality::CannotHold {
            first_failing_index,
        } => {
            json!({"task": task.name(), "holds": false, "q": null, "first_failing": critical(task, *first_failing_index)})
        }
    }
}

fn quality_line(task: &Task, quality: &Quality) -> String {
    match quality {
        Quality::Holds {
            q, critical_index, ..
        } => format!(
            "  task {:<10} Q = {q:.4} (critical sample k = {critical_index})",
            task.name()
        ),
        Quality::CannotHold {
            first_failing_index,
        } => format!(
            "  task {:<10} cannot hold: sample k = {first_failing_index} cannot be equilibrated",
            task.name()
        ),
    }
}

fn evaluate(
    contacts: &[GraspContact],
    settings: &QualitySettings,
    tasks: &[Task],
) -> Result<Vec<Quality>, Failure> {
    tasks
        .iter()
        .map(|t| q(contacts, settings, t).map_err(|e| Failure::Other(e.into())))
        .collect()
}

fn classical(
    contacts: &[GraspContact],
    settings: &QualitySettings,
    rho: f64,
) -> Result<ClassicalMetrics, Failure> {
    classical_metrics(
        contacts,
        &settings.model,
        settings.tangent_basis,
        &ClassicalSettings::with_torque_scale(rho),
    )
    .map_err(|e| Failure::Other(e.into()))
}

/// A contact set's torque scale without an object: the largest distance from the contacts'
/// centroid to a contact.
fn contacts_torque_scale(contacts: &[GraspContact]) -> f64 {
    let n = contacts.len().max(1) as f64;
    let c = contacts
        .iter()
        .map(|c| c.position.coords)
        .sum::<grasplan::geometry::Vector3>()
        / n;
    let r = contacts
        .iter()
        .map(|p| (p.position.coords - c).norm())
        .fold(0.0, f64::max);
    if r > 0.0 {
        r
    } else {
        1.0
    }
}

fn classical_json(m: &ClassicalMetrics, from: &str) -> serde_json::Value {
    json!({
        "force_closure": m.force_closure,
        "force_closure_margin": m.force_closure_margin,
        "eps_l1": m.eps_l1,
        "eps_linf": m.eps_linf,
        "gws_volume": m.gws_volume,
        "torque_scale": m.torque_scale,
        "torque_scale_from": from,
        "edges": m.edges,
    })
}

fn classical_text(m: &ClassicalMetrics, unit: &str) -> String {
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
        let mut rho = (torque_scale, "given");
        if let Some(sp) = scene {
            let sc = load(sp, common)?;
            let k = sc.length_unit.to(set.length_unit);
            tasks.extend(sc.tasks.iter().map(|t| t.scaled_lengths(k)));
            if rho.0.is_none() {
                rho = (
                    Some(
                        default_torque_scale(&sc.object).map_err(|e| Failure::Other(e.into()))? * k,
                    ),
                    "centroid_to_surface",
                );
            }
        }
        let (rho, rho_from) = match rho {
            (Some(r), from) => (r, from),
            (None, _) => (contacts_torque_scale(&set.contacts), "contacts_centroid"),
        };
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
            parallel: false,
        };
        let qs = pool.install(|| evaluate(&set.contacts, &settings, &tasks))?;
        let metrics = classical(&set.contacts, &settings, rho)?;
        let _ = writeln!(
            text,
            "contacts   {} ({} contacts)",
            cpath.display(),
            set.contacts.len()
        );
        let _ = writeln!(
            text,
            "{}",
            classical_text(&metrics, set.length_unit.symbol())
        );
        for (t, qv) in tasks.iter().zip(&qs) {
            any_cannot_hold |= qv.value().is_none();
            let _ = writeln!(text, "{}", quality_line(t, qv));
        }
        json!({
            "schema": "grasplan-quality/1",
            "contacts": cpath.display().to_string(),
            "units": {"length": set.length_unit.symbol(), "force": "N"},
            "tasks": tasks.iter().zip(&qs).map(|(t, qv)| quality_json(t, qv)).collect::<Vec<_>>(),
            "classical": classical_json(&metrics, rho_from),
        })
    } else {
        let sp = scene.ok_or_else(|| {
            input("give a scene (with --grasp or --placement) or --contacts FILE")
        })?;
        let sc = load(sp, common)?;
        let (rho, rho_from) = match torque_scale {
            Some(r) => (r, "given"),
            None => (
                default_torque_scale(&sc.object).map_err(|e| Failure::Other(e.into()))?,
                "centroid_to_surface",
            ),
        };
        let no_progress = |_: grasplan::plan::Phase, _: usize, _: usize| {};
        let search = match (grasp, placement) {
            (Some(_), None) => pool
                .install(|| search_scene(&sc, &no_progress))
                .map_err(|e| {
                    Failure::Input(anyhow::Error::from(e).context(sp.display().to_string()))
                })?,
            (None, Some(p)) => {
                let (set_name, vals) = parse_placement(p)?;
                let base = match &set_name {
                    Some(n) => sc
                        .placement_sets
                        .iter()
                        .find(|s| &s.name == n)
                        .ok_or_else(|| input(format!("--placement: no placement set `{n}`")))?,
                    None => &sc.placement_sets[0],
                };
                // φ is an angle on a sphere patch and a length (already in scene units) on a disc.
                let angle = sc.angle_unit.radians();
                let (names, phi_scale) = match base.patch {
                    Patch::Sphere { .. } => (["phi", "psi", "theta"], angle),
                    Patch::Disc { .. } => (["phi", "psi", "theta"], 1.0),
                    Patch::Approach { .. } => (["elevation", "azimuth", "theta"], angle),
                };
                if let Some((k, _)) = vals.iter().find(|(k, _)| !names.contains(&k.as_str())) {
                    return Err(input(format!(
                        "--placement: set `{}` takes {}, not `{k}`",
                        base.name,
                        names.join(", ")
                    )));
                }
                let v = |i: usize, s: f64| -> Result<f64, Failure> {
                    let x = vals
                        .iter()
                        .rev()
                        .find(|(k, _)| k == names[i])
                        .map(|(_, x)| *x)
                        .ok_or_else(|| input(format!("--placement: `{}` is missing", names[i])))?;
                    Ok(x * s)
                };
                let one = base.at([v(0, phi_scale)?, v(1, angle)?, v(2, angle)?]);
                pool.install(|| search_sets(&sc, std::slice::from_ref(&one), &no_progress))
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
        let settings = QualitySettings {
            parallel: false,
            ..quality_settings(&sc.contact)
        };
        let mut grasps = Vec::new();
        for id in ids {
            let g = &search.grasps[id];
            let gr = grasp_report(&sc, &search, id, g);
            let contacts = grasp_contacts(g, &sc.contact).map_err(|e| Failure::Other(e.into()))?;
            let qs = pool.install(|| evaluate(&contacts, &settings, &sc.tasks))?;
            let metrics = classical(&contacts, &settings, rho)?;
            let _ = writeln!(text, "grasp {id}   {}", placement_text(&sc, &gr));
            for (t, qv) in sc.tasks.iter().zip(&qs) {
                any_cannot_hold |= qv.value().is_none();
                let _ = writeln!(text, "{}", quality_line(t, qv));
            }
            let _ = writeln!(
                text,
                "{}",
                classical_text(&metrics, sc.length_unit.symbol())
            );
            grasps.push(json!({
                "grasp": gr,
                "tasks": sc.tasks.iter().zip(&qs).map(|(t, qv)| quality_json(t, qv)).collect::<Vec<_>>(),
                "classical": classical_json(&metrics, rho_from),
            }));
        }
        let empty = grasps.is_empty();
        let value = json!({
            "schema": "grasplan-quality/1",
            "scene": sc.name,
            "units": {"length": sc.length_unit.symbol(), "angle": "rad", "force": "N"},
            "grasps": grasps,
        });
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
