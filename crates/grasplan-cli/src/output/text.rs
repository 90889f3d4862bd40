//! The readable summary printed by `grasplan plan` and `grasplan feasible`.

use grasplan::files::scene::Scene;
use grasplan::plan::report::{ContactReport, GraspReport, ParamValue, RefinedReport, Report};
use grasplan::plan::PlanResult;
use grasplan::problem::Problem;
use std::collections::BTreeMap;
use std::fmt::Write;

fn ms(s: f64) -> String {
    if s < 1.0 {
        format!("{:.1} ms", s * 1e3)
    } else {
        format!("{s:.2} s")
    }
}

/// A placement in the scene's units: `sphere S: φ = 0°, ψ = 180°, θ = 0°`.
pub fn placement_text(problem: &Problem, g: &GraspReport) -> String {
    placement_map_text(problem, &g.placement)
}

/// A placement given by its set and parameters by name, in the scene's units.
fn placement_map_text(problem: &Problem, placement: &BTreeMap<String, ParamValue>) -> String {
    use grasplan::plan::report::ParamValue as Value;
    let set = match placement.get("set") {
        Some(Value::Text(s)) => s.clone(),
        _ => String::new(),
    };
    let is_disc = problem
        .placement_sets
        .iter()
        .find(|s| s.name == set)
        .map(|s| matches!(s.patch, grasplan::hand::placement::Patch::Disc { .. }))
        .unwrap_or(false);
    let mut parts = Vec::new();
    for (name, symbol) in [
        ("phi", "φ"),
        ("psi", "ψ"),
        ("elevation", "elevation"),
        ("azimuth", "azimuth"),
        ("theta", "θ"),
    ] {
        if let Some(Value::Number(v)) = placement.get(name) {
            if name == "phi" && is_disc {
                parts.push(format!(
                    "{symbol} = {v:.4} {}",
                    problem.length_unit.symbol()
                ));
            } else {
                parts.push(format!("{symbol} = {:.4}°", v.to_degrees()));
            }
        }
    }
    format!("{set}: {}", parts.join(", "))
}

fn grasp_block(out: &mut String, problem: &Problem, g: &GraspReport) {
    contacts_block(out, problem, &g.placement, &g.joints, &g.contacts);
}

/// A grasp's placement, joints and contacts.
fn contacts_block(
    out: &mut String,
    problem: &Problem,
    placement: &BTreeMap<String, ParamValue>,
    joints: &[Vec<f64>],
    contacts: &[ContactReport],
) {
    let unit = problem.length_unit.symbol();
    let _ = writeln!(
        out,
        "  placement  {}",
        placement_map_text(problem, placement)
    );
    // Revolute joints in rad (and as a multiple of π), prismatic ones in the length unit.
    let fingers = problem.hand.fingers();
    let mut prismatic = false;
    let joints: Vec<String> = joints
        .iter()
        .enumerate()
        .map(|(fi, j)| {
            j.iter()
                .enumerate()
                .map(|(ji, q)| {
                    let kind = fingers
                        .get(fi)
                        .and_then(|f| f.joints().get(ji))
                        .map(|j| j.kind);
                    if kind == Some(grasplan::hand::JointKind::Prismatic) {
                        prismatic = true;
                        format!("{q:.6} {unit}")
                    } else {
                        format!("{q:.6} ({:.4}π)", q / std::f64::consts::PI)
                    }
                })
                .collect::<Vec<_>>()
                .join(" ")
        })
        .collect();
    let units = if prismatic { "" } else { " [rad]" };
    let _ = writeln!(out, "  joints     {}{units}", joints.join(", "));
    let by: Vec<String> = contacts
        .iter()
        .map(|c| match &c.link {
            Some(link) => format!("{} ({link})", c.by),
            None => c.by.clone(),
        })
        .collect();
    let width = by.iter().map(|b| b.chars().count()).fold(10, usize::max);
    let _ = writeln!(
        out,
        "  contacts   {:<width$} {:>28}   {:>26}   part",
        "",
        format!("position [{unit}]"),
        "inward normal"
    );
    for (c, by) in contacts.iter().zip(&by) {
        let _ = writeln!(
            out,
            "             {:<width$} [{:>8.3} {:>8.3} {:>8.3}]   [{:>7.4} {:>7.4} {:>7.4}]   {}",
            by,
            c.position[0],
            c.position[1],
            c.position[2],
            c.normal[0],
            c.normal[1],
            c.normal[2],
            c.part.as_deref().unwrap_or("-")
        );
    }
}

/// A link's name, its joints and its convex pieces, for `grasplan hand`.
fn link_line(l: &grasplan::files::hand::LinkSummary, u: &str) -> String {
    let pieces: Vec<String> = l
        .pieces
        .iter()
        .map(|(kind, r)| format!("{kind} (radius {r:.3} {u})"))
        .collect();
    let speed = if l.joints == 0 {
        String::new()
    } else {
        format!(
            "; after {} joint{}, speed ≤ {:.3} {u} per unit of s",
            l.joints,
            if l.joints == 1 { "" } else { "s" },
            l.speed_bound
        )
    };
    format!("{:<24} {}{speed}", l.name, pieces.join(", "))
}

/// The summary.
pub fn summary(scene: &Scene, result: &PlanResult, report: &Report, feasible_only: bool) -> String {
    let problem = &scene.problem;
    let mut out = String::new();
    let s = &report.search;
    let _ = writeln!(
        out,
        "scene      {} ({})",
        problem.name,
        scene.path.display()
    );
    let _ = writeln!(
        out,
        "hand       {} ({} fingers); object {} parts",
        problem.hand.name(),
        problem.hand.fingers().len(),
        problem.object.parts().len()
    );
    for m in &report.meshes {
        let volume = match (m.volume_error, m.covered_fraction, m.excess_fraction) {
            (Some(e), Some(c), Some(x)) => format!(
                "volume error {:.2} % (covered {:.2} %, excess {:.2} %)",
                100.0 * e,
                100.0 * c,
                100.0 * x
            ),
            _ => "no volume error (not closed)".to_string(),
        };
        let _ = writeln!(
            out,
            "mesh       {} ({}): {} triangles, {} part{}{}, {volume}, {} {:.3} s",
            m.name,
            m.file,
            m.triangles,
            m.parts,
            if m.parts == 1 { "" } else { "s" },
            if m.convex { " (convex)" } else { "" },
            if m.cached {
                "from the cache in"
            } else {
                "decomposed in"
            },
            m.decomposition_s
        );
    }
    let _ = writeln!(
        out,
        "placements {} ({} distinct hand poses); coupling tolerance {} rad",
        s.placements, s.distinct_poses, report.settings.coupling_tolerance
    );
    if s.dropped_placements > 0 {
        let _ = writeln!(
            out,
            "dropped    {} approach placement{} (palm point not on the object's surface)",
            s.dropped_placements,
            if s.dropped_placements == 1 { "" } else { "s" }
        );
    }
    let closing = if s.rejected.is_some() {
        "closing to first contact, whole hand"
    } else {
        "every root, fingertips (the paper's Algorithm 1)"
    };
    let _ = writeln!(
        out,
        "feasible   {} grasps ({} on distinct poses); {closing}",
        s.grasps, s.grasps_on_distinct_poses
    );
    if let Some(r) = &s.rejected {
        let _ = writeln!(
            out,
            "rejected   {} placements with the open hand in the object, {} approaches missing \
             the object, {} closed hands with fewer than two contacts, {} with links of two \
             fingers intersecting",
            r.open_hand_intersecting, r.approach_missed, r.too_few_contacts, r.fingers_colliding
        );
    }
    if report.grasps.is_empty() {
        let _ = writeln!(
            out,
            "\nno feasible grasp: no placement has every finger touching at one coupled joint \
             value (try a larger --coupling-tolerance)"
        );
    }
    if !feasible_only {
        let _ = writeln!(
            out,
            "model      {}{}, μ = {}, f^U = {} N, tangent basis {}, palm {}",
            report.settings.contact_model,
            report
                .settings
                .edges
                .map(|l| format!(" (l = {l})"))
                .unwrap_or_default(),
            report.settings.mu,
            report.settings.f_max,
            report.settings.tangent_basis,
            if report.settings.palm_contact {
                "a contact"
            } else {
                "not a contact"
            }
        );
        for t in &report.tasks {
            let _ = writeln!(out, "\ntask {} ({}, {} samples)", t.name, t.kind, t.samples);
            if let Some(m) = &t.mass_properties {
                let [x, y, z] = m.center;
                let i = m.inertia;
                let unit = problem.length_unit.symbol();
                let _ = writeln!(
                    out,
                    "  body       m = {:.6} kg, centre [{x:.4}, {y:.4}, {z:.4}] {unit}; about it \
                     I_xx, I_yy, I_zz = {:.4}, {:.4}, {:.4} and I_xy, I_xz, I_yz = {:.4}, \
                     {:.4}, {:.4} kg·{unit}²",
                    m.mass, i[0][0], i[1][1], i[2][2], i[0][1], i[0][2], i[1][2]
                );
            }
            match &t.optimum {
                None if report.grasps.is_empty() => {
                    let _ = writeln!(out, "  no optimum: there is no feasible grasp");
                }
                None => {
                    let _ = writeln!(out, "  no feasible grasp can hold this task");
                }
                Some(o) => {
                    let at = match (o.critical.time, o.critical.vertex) {
                        (Some(time), _) => format!("t = {time:.4} s"),
                        (_, Some(v)) => format!("vertex {v}"),
                        _ => String::new(),
                    };
                    let _ = writeln!(
                        out,
                        "  optimum    grasp {}: Q = {:.4} (critical sample k = {}, {at})",
                        o.grasp, o.q, o.critical.index
                    );
                    grasp_block(&mut out, problem, &report.grasps[o.grasp]);
                    let pruned_by = match report.settings.search_order.as_str() {
                        "best-first" => "on their bounds",
                        _ => "at k̂",
                    };
                    let cone = if t.cone_solves > 0 {
                        format!(", {} interior-point solves", t.cone_solves)
                    } else {
                        String::new()
                    };
                    let _ = writeln!(
                        out,
                        "  search     {} of {} grasps evaluated along the task, {} pruned {pruned_by}; {} LP solves{cone}",
                        t.full_evaluations,
                        report.grasps.len(),
                        t.pruned,
                        t.lp_solves
                    );
                    if let Some(r) = &t.refined {
                        refined_block(&mut out, problem, r);
                    }
                }
            }
        }
        if !report.tasks.is_empty() {
            let _ = writeln!(
                out,
                "\ncross table: Q of each task's optimum (rows) under every task (columns)"
            );
            let mut header = format!("  {:<12}", "optimum of");
            for t in &report.tasks {
                let _ = write!(header, " {:>10}", t.name);
            }
            let _ = writeln!(out, "{header}");
            for row in &report.cross {
                let mut line = format!("  {:<12}", row.optimum_of);
                for t in &report.tasks {
                    let cell = match row.q.get(&t.name).copied().flatten() {
                        Some(q) => format!("{q:.4}"),
                        None => "-".into(),
                    };
                    let _ = write!(line, " {cell:>10}");
                }
                let _ = writeln!(out, "{line}");
            }
        }
    }
    let t = &result.timing;
    let _ = writeln!(
        out,
        "\ntime       feasible {}, optimum {}, cross {}, total {}",
        ms(t.feasible),
        ms(t.optimum),
        ms(t.cross),
        ms(t.total)
    );
    out
}

/// A task's optimum refined off the grid: its Q beside the grid's, the grasp, the work.
fn refined_block(out: &mut String, problem: &Problem, r: &RefinedReport) {
    let at = match (r.critical.time, r.critical.vertex) {
        (Some(time), _) => format!("t = {time:.4} s"),
        (_, Some(v)) => format!("vertex {v}"),
        _ => String::new(),
    };
    let _ = writeln!(
        out,
        "  refined    Q = {:.4} against the grid's {:.4} ({:.2} % lower; critical sample k = {}, {at})",
        r.q,
        r.grid_q,
        100.0 * r.improvement,
        r.critical.index
    );
    contacts_block(out, problem, &r.placement, &r.joints, &r.contacts);
    let starts: Vec<String> = r
        .starts
        .iter()
        .map(|s| {
            format!(
                "grasp {} {:.4} → {:.4}{}",
                s.grasp,
                s.grid_q,
                s.q,
                if s.converged { "" } else { " (budget)" }
            )
        })
        .collect();
    let _ = writeln!(
        out,
        "  refining   {} placement evaluations in {} from {} start{} ({}), best from start {}",
        r.evaluations,
        ms(r.time_s),
        r.starts.len(),
        if r.starts.len() == 1 { "" } else { "s" },
        starts.join(", "),
        r.start + 1
    );
}

/// The classical metrics beside Q: each reported grasp's line (the tasks' optima, or with
/// `--all-q` those optima only, to keep the summary short) and the ranking by ε.
pub fn classical(
    problem: &Problem,
    report: &Report,
    c: &grasplan::plan::report::ClassicalReport,
) -> String {
    let unit = problem.length_unit.symbol();
    let mut out = String::new();
    let edges = c
        .edges
        .map(|l| format!(", cones of {l} edges"))
        .unwrap_or_default();
    let _ = writeln!(
        out,
        "classical metrics (unit normal forces, torque scale ρ = {:.4} {unit}{edges}):",
        c.torque_scale
    );
    let mut shown: Vec<usize> = report
        .tasks
        .iter()
        .filter_map(|t| t.optimum.as_ref().map(|o| o.grasp))
        .collect();
    if let Some(r) = c.rank_by.as_ref().and_then(|r| r.grasp) {
        shown.push(r);
    }
    shown.sort_unstable();
    shown.dedup();
    for id in shown {
        if let Some(g) = c.grasps.iter().find(|g| g.grasp == id) {
            let _ = writeln!(out, "  grasp {id:<5} {}", classical_line(g));
        }
    }
    if let Some(r) = &c.rank_by {
        match (r.grasp, r.value) {
            (Some(g), Some(v)) => {
                let qs: Vec<String> =
                    r.q.iter()
                        .map(|(t, q)| match q {
                            Some(q) => format!("{t} Q = {q:.4}"),
                            None => format!("{t} cannot hold"),
                        })
                        .collect();
                let _ = writeln!(
                    out,
                    "ranked by {}: grasp {g} is best ({} = {v:.6}); under the tasks: {}",
                    r.metric,
                    r.metric,
                    qs.join(", ")
                );
            }
            _ => {
                let _ = writeln!(out, "ranked by {}: no grasp has it", r.metric);
            }
        }
    }
    out
}

/// One grasp's classical metrics on a line.
pub fn classical_line(g: &grasplan::plan::report::ClassicalGraspReport) -> String {
    let linf = g
        .eps_linf
        .map(|e| format!("{e:.6}"))
        .unwrap_or_else(|| "not computed".into());
    format!(
        "force closure {} (margin {:.3e}), ε₁ = {:.6}, ε∞ = {linf}, GWS volume = {:.4e}",
        if g.force_closure { "yes" } else { "no" },
        g.force_closure_margin,
        g.eps_l1,
        g.gws_volume
    )
}

/// The end of `grasplan batch`: the counts, each item's line (its optima, or its error),
/// and where the results are.
pub fn batch_summary(
    summary: &grasplan::files::batch::BatchSummary,
    out: &std::path::Path,
    seconds: f64,
) -> String {
    use grasplan::files::batch::ItemStatus;
    let rows = &summary.rows;
    let count = |s: ItemStatus| rows.iter().filter(|r| r.status == s).count();
    let mut text = String::new();
    for r in rows {
        let mut line = format!("{:<20} {:<6}", r.item, r.status.as_str());
        if let Some(n) = r.feasible {
            line.push_str(&format!(" {n:>5} feasible"));
        }
        for t in &r.tasks {
            match t.optimum {
                Some((g, q)) => line.push_str(&format!("  {}: Q = {q:.4} (grasp {g})", t.task)),
                None => line.push_str(&format!("  {}: no grasp holds", t.task)),
            }
        }
        if let Some(e) = &r.error {
            line.push_str(&format!("  {e}"));
        }
        if r.resumed {
            line.push_str("  (done before)");
        }
        let _ = writeln!(text, "{}", line.trim_end());
    }
    let _ = writeln!(
        text,
        "batch      {} items: {} ok, {} empty, {} failed; {} done before; {seconds:.2} s wall",
        rows.len(),
        count(ItemStatus::Ok),
        count(ItemStatus::Empty),
        count(ItemStatus::Error),
        rows.iter().filter(|r| r.resumed).count(),
    );
    let _ = writeln!(
        text,
        "results    {} (reports in {})",
        out.join("results.csv").display(),
        out.join("reports").display()
    );
    text
}

/// `grasplan hand`: the hand as grasplan understood it.
pub fn hand(h: &grasplan::files::hand::HandSummary) -> String {
    let mut t = String::new();
    let u = &h.length_unit;
    let _ = writeln!(t, "hand       {} ({})", h.name, h.file);
    if let Some(m) = &h.manifest {
        let _ = writeln!(t, "manifest   {m}");
    }
    let _ = writeln!(
        t,
        "coupling   {}; palm contact [{:.3}, {:.3}, {:.3}] {u}; approach +z; reach {:.3} {u}",
        h.coupling, h.palm_point[0], h.palm_point[1], h.palm_point[2], h.reach
    );
    for f in &h.fingers {
        let _ = writeln!(
            t,
            "finger     {}: {} joints, s in [{:.4}, {:.4}], {} tip (radius {:.3} {u}), d = [{:.3}, {:.3}, {:.3}]",
            f.name,
            f.joints.len(),
            f.closing_range[0],
            f.closing_range[1],
            f.tip,
            f.tip_radius,
            f.direction[0],
            f.direction[1],
            f.direction[2]
        );
        for j in &f.joints {
            let motion = if j.ratio == 0.0 {
                format!("held at {:.4}", j.offset)
            } else {
                format!("q = {:.4} + {:.4}·s", j.offset, j.ratio)
            };
            let _ = writeln!(
                t,
                "  joint    {:<24} {:<9} limits [{:.4}, {:.4}]  {motion}",
                j.name, j.kind, j.limits[0], j.limits[1]
            );
        }
        let _ = writeln!(
            t,
            "  tip      open [{:.3}, {:.3}, {:.3}] {u}, closed [{:.3}, {:.3}, {:.3}] {u}",
            f.tip_open[0],
            f.tip_open[1],
            f.tip_open[2],
            f.tip_closed[0],
            f.tip_closed[1],
            f.tip_closed[2]
        );
        for l in &f.links {
            let _ = writeln!(t, "  link     {}", link_line(l, u));
        }
    }
    for l in &h.palm_links {
        let _ = writeln!(t, "palm link  {}", link_line(l, u));
    }
    let _ = writeln!(
        t,
        "closing    {} (a scene's default for this hand)",
        h.closing
    );
    for w in &h.warnings {
        let _ = writeln!(t, "warning    {w}");
    }
    t
}
