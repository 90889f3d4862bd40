//! The refinement of each task's optimum off the placement grid (`plan::refine`), on the
//! paper's bulb and bottle: it never does worse than the grid, its optimum is what a fresh
//! plan at the refined placement finds (bit for bit), it is deterministic for any number
//! of threads, and on the bulb it gains more than its stopping tolerance could explain and
//! beats a finer grid given the same budget of placement evaluations; a step whose palm
//! leaves the object is infeasible, not an error.

use grasplan::files::scene::{load_scene, Scene, SceneOverrides};
use grasplan::plan::refine::{finer_grid, refine, RefineSettings, Refinement};
use grasplan::plan::{
    grasp_contacts, quality_settings, search_sets, PlanError, PlanResult, Planner, Silent,
};
use grasplan::quality::{q, Quality, QualitySettings};
use grasplan::task::Task;
use std::path::Path;

fn scene(name: &str) -> Scene {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name);
    load_scene(&path, &SceneOverrides::default()).unwrap()
}

fn planned(name: &str) -> (Scene, PlanResult) {
    let s = scene(name);
    let r = Planner::default()
        .plan(&s.problem)
        .map(|p| p.result)
        .unwrap();
    (s, r)
}

fn refined(s: &Scene, r: &PlanResult) -> Vec<Option<Refinement>> {
    refine(&s.problem, r, &RefineSettings::default()).unwrap()
}

/// The smallest Q (ties to the first grasp) and its critical sample among the feasible
/// grasps of a fresh Algorithm 1 at the one placement `params` of placement set `set`, each
/// grasp's Q evaluated whole; `None` when there is none that holds, or the placement cannot
/// be made.
fn fresh_q_at(s: &Scene, set: usize, params: [f64; 3], task: &Task) -> Option<(f64, usize)> {
    let one = s.problem.placement_sets[set].at(params);
    let search = search_sets(&s.problem, std::slice::from_ref(&one), &Silent).ok()?;
    let settings = QualitySettings {
        parallel: false,
        ..quality_settings(&s.problem.contact)
    };
    let mut best: Option<(f64, usize)> = None;
    for g in &search.grasps {
        let contacts = grasp_contacts(g, &s.problem.contact).unwrap();
        if let Quality::Holds {
            q, critical_index, ..
        } = q(&contacts, &settings, task).unwrap()
        {
            if best.is_none_or(|(b, _)| q < b) {
                best = Some((q, critical_index));
            }
        }
    }
    best
}

#[test]
fn refined_q_is_never_above_the_grid_q_and_the_first_start_is_the_grid_optimum() {
    for name in ["bulb.toml", "bottle.toml"] {
        let (s, r) = planned(name);
        for (tr, rf) in r.tasks.iter().zip(refined(&s, &r)) {
            let o = tr.optimum.as_ref().unwrap();
            let rf = rf.unwrap();
            assert_eq!(
                (rf.grid_grasp, rf.grid_q),
                (o.grasp, o.q),
                "{name} {}",
                tr.name
            );
            assert!(
                rf.q <= rf.grid_q,
                "{name} {}: {} > {}",
                tr.name,
                rf.q,
                rf.grid_q
            );
            assert_eq!(rf.starts.len(), 3, "{name} {}", tr.name);
            assert_eq!((rf.starts[0].grasp, rf.starts[0].grid_q), (o.grasp, o.q));
            for st in &rf.starts {
                assert!(st.q <= st.grid_q, "{name} {}: start {st:?}", tr.name);
                // A later start's grid Q is no better than the optimum's.
                assert!(st.grid_q >= o.q, "{name} {}: start {st:?}", tr.name);
                assert!(st.evaluations <= RefineSettings::default().max_evaluations);
            }
            assert_eq!(rf.q, rf.starts[rf.start].q);
            assert_eq!(
                rf.evaluations,
                rf.starts.iter().map(|st| st.evaluations).sum::<usize>()
            );
            // The starts are on distinct hand poses.
            let poses: Vec<usize> = rf
                .starts
                .iter()
                .map(|st| {
                    let p = r.search.grasps[st.grasp].placement;
                    r.search.duplicate_of[p].unwrap_or(p)
                })
                .collect();
            for (i, p) in poses.iter().enumerate() {
                assert!(!poses[..i].contains(p), "{name} {}: {poses:?}", tr.name);
            }
        }
    }
}

#[test]
fn refined_placement_re_evaluated_from_scratch_gives_the_same_q_bit_for_bit() {
    for name in ["bulb.toml", "bottle.toml"] {
        let (s, r) = planned(name);
        for (task, rf) in s.problem.tasks.iter().zip(refined(&s, &r)) {
            let rf = rf.unwrap();
            let params = rf.placement.params.map(|(_, v)| v);
            assert_eq!(params, rf.starts[rf.start].params);
            let (fresh, critical) = fresh_q_at(&s, rf.placement.set, params, task).unwrap();
            // Bit for bit: the same placement, Algorithm 1 and the same solves.
            assert_eq!(fresh.to_bits(), rf.q.to_bits(), "{name} {}", task.name());
            assert_eq!(critical, rf.critical_index, "{name} {}", task.name());
            // The grasp reported is the one found there.
            let contacts = grasp_contacts(&rf.grasp, &s.problem.contact).unwrap();
            let settings = quality_settings(&s.problem.contact);
            assert_eq!(
                q(&contacts, &settings, task)
                    .unwrap()
                    .value()
                    .map(f64::to_bits),
                Some(rf.q.to_bits())
            );
        }
    }
}

/// A refinement without its wall time.
fn timeless(mut v: Vec<Option<Refinement>>) -> Vec<Option<Refinement>> {
    for r in v.iter_mut().flatten() {
        r.seconds = 0.0;
    }
    v
}

#[test]
fn refinement_is_identical_across_runs_and_for_one_and_two_threads() {
    for name in ["bulb.toml", "bottle.toml"] {
        let (s, r) = planned(name);
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            timeless(pool.install(|| refined(&s, &r)))
        };
        let one = run(1);
        assert_eq!(one, run(1), "{name}: two runs differ");
        assert_eq!(one, run(2), "{name}: one and two threads differ");
    }
}

#[test]
fn bulb_refinement_gains_more_than_its_tolerance_explains_and_beats_a_finer_grid() {
    let (s, r) = planned("bulb.toml");
    let settings = RefineSettings::default();
    let rfs = refined(&s, &r);
    let set = &s.problem.placement_sets[0];
    // The grid steps of φ, ψ, θ (22.5°, 45°, 15°).
    let steps = [22.5f64, 45.0, 15.0].map(f64::to_radians);
    for (task, rf) in s.problem.tasks.iter().zip(&rfs) {
        let rf = rf.as_ref().unwrap();
        let p = rf.placement.params.map(|(_, v)| v);
        // What the tolerance could explain: the change of Q over a move of one stopping
        // tolerance along any parameter from the refined placement.
        let mut explained: f64 = 0.0;
        for i in 0..3 {
            for sign in [1.0, -1.0] {
                let mut x = p;
                x[i] += sign * settings.tolerance * steps[i];
                if i == 0 && x[0] < 0.0 {
                    continue; // outside the patch's φ range
                }
                if let Some((qx, _)) = fresh_q_at(&s, 0, x, task) {
                    explained = explained.max((qx - rf.q).abs());
                }
            }
        }
        let gain = rf.grid_q - rf.q;
        assert!(
            gain > explained,
            "task {}: gain {gain} against {explained} within the tolerance",
            task.name()
        );
        assert!(
            rf.improvement() > 3e-3,
            "task {}: {}",
            task.name(),
            rf.improvement()
        );
    }
    // The finer grid with the same budget: the grid's 320 placements and every placement
    // the refinement evaluated (both tasks), at least.
    let evaluations: usize = rfs.iter().flatten().map(|r| r.evaluations).sum();
    let budget = r.search.stats.placements + evaluations;
    let (finer, n) = finer_grid(set, budget).unwrap();
    assert!(n >= budget);
    let mut fine = s.clone();
    fine.problem.placement_sets = vec![finer];
    let fr = Planner::default()
        .plan(&fine.problem)
        .map(|p| p.result)
        .unwrap();
    assert_eq!(fr.search.stats.placements, n);
    for ((task, rf), ft) in s.problem.tasks.iter().zip(&rfs).zip(&fr.tasks) {
        let fq = ft.optimum.as_ref().unwrap().q;
        let rq = rf.as_ref().unwrap().q;
        assert!(
            rq < fq,
            "task {}: refined {rq} against the finer grid's {fq}",
            task.name()
        );
    }
}

#[test]
fn finer_grid_divides_every_step_evenly_over_the_same_ranges() {
    let s = scene("bulb.toml");
    let set = &s.problem.placement_sets[0];
    // 5 φ × 8 ψ × 8 θ; doubling every count of intervals: 9 × 16 × 16 = 2,304 (the bench's
    // grid with the steps halved).
    let (finer, n) = finer_grid(set, 2304).unwrap();
    assert_eq!(n, 2304);
    let count = finer
        .placements(0, &s.problem.hand.palm().point, &s.problem.object)
        .unwrap()
        .len();
    assert_eq!(count, 2304);
    // The grid itself when it is already large enough.
    assert_eq!(finer_grid(set, 320).unwrap(), (set.clone(), 320));
}

#[test]
fn refine_settings_out_of_range_are_errors() {
    let (s, r) = planned("bulb.toml");
    let d = RefineSettings::default();
    for (bad, name) in [
        (RefineSettings { starts: 0, ..d }, "refine.starts"),
        (
            RefineSettings {
                tolerance: f64::NAN,
                ..d
            },
            "refine.tolerance",
        ),
        (
            RefineSettings {
                tolerance: 0.5,
                ..d
            },
            "refine.tolerance",
        ),
        (
            RefineSettings {
                initial_step: 0.0,
                ..d
            },
            "refine.initial_step",
        ),
        (
            RefineSettings {
                max_evaluations: 0,
                ..d
            },
            "refine.max_evaluations",
        ),
    ] {
        match refine(&s.problem, &r, &bad) {
            Err(PlanError::BadSetting { name: n, .. }) => assert_eq!(n, name),
            other => panic!("{bad:?}: {other:?}"),
        }
    }
}

#[test]
fn one_start_and_a_small_budget_stop_early_but_never_do_worse() {
    let (s, r) = planned("bottle.toml");
    let settings = RefineSettings {
        starts: 1,
        max_evaluations: 20,
        ..RefineSettings::default()
    };
    for rf in refine(&s.problem, &r, &settings).unwrap() {
        let rf = rf.unwrap();
        assert_eq!(rf.starts.len(), 1);
        assert!(!rf.starts[0].converged);
        assert!(rf.evaluations <= 20);
        assert!(rf.q <= rf.grid_q);
    }
}

#[test]
fn a_step_whose_palm_leaves_the_object_is_infeasible_not_an_error() {
    use grasplan::hand::placement::{Grid, Patch};
    // The bottle with radii 0 and 6 mm only: the first steps (3 mm) from φ = 6 poll φ = 9,
    // beyond the upper face of E (radius 10 cos 30° = 8.66 mm).
    let mut s = scene("bottle.toml");
    if let Patch::Disc { phi, .. } = &mut s.problem.placement_sets[0].patch {
        *phi = Grid::Values(vec![0.0, 6.0]);
    }
    let r = Planner::default()
        .plan(&s.problem)
        .map(|p| p.result)
        .unwrap();
    let off = s.problem.placement_sets[0].at([9.0, 0.0, 0.0]);
    assert!(matches!(
        search_sets(&s.problem, std::slice::from_ref(&off), &Silent),
        Err(PlanError::Feasible(_))
    ));
    let rfs = refine(&s.problem, &r, &RefineSettings::default()).unwrap();
    let mut from_the_rim = 0;
    for rf in rfs.iter().flatten() {
        for st in &rf.starts {
            let p = r.search.placements[r.search.grasps[st.grasp].placement].params[0].1;
            from_the_rim += usize::from(p == 6.0);
            assert!(st.params[0] <= 10.0 * 30f64.to_radians().cos(), "{st:?}");
        }
        assert!(rf.q <= rf.grid_q);
    }
    assert!(
        from_the_rim > 0,
        "no start at φ = 6 mm: the test tests nothing"
    );
}
