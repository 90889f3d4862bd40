//! Tasks: the paper's formulas, CSV tables, wrench boxes, and bad input.

use grasplan::task::{SampleAt, Task, TaskError, TaskKind};
use std::f64::consts::PI;

const WA: [&str; 6] = [
    "0.5*cos(2.4*pi*t) + 10",
    "(2 + 0.5*sin(2.4*pi*t))*sin(0.4*pi*t)",
    "(2 + 0.5*sin(2.4*pi*t))*cos(0.4*pi*t)",
    "cos(sin(1.2*pi*t))*sin(cos(0.4*pi*t))",
    "sin(sin(1.2*pi*t))",
    "cos(sin(1.2*pi*t))*cos(cos(0.4*pi*t))",
];

fn wa_exact(t: f64) -> [f64; 6] {
    let a = 2.0 + 0.5 * (2.4 * PI * t).sin();
    [
        0.5 * (2.4 * PI * t).cos() + 10.0,
        a * (0.4 * PI * t).sin(),
        a * (0.4 * PI * t).cos(),
        (1.2 * PI * t).sin().cos() * (0.4 * PI * t).cos().sin(),
        (1.2 * PI * t).sin().sin(),
        (1.2 * PI * t).sin().cos() * (0.4 * PI * t).cos().cos(),
    ]
}

/// The paper's wᵇ (Example 1): wᵃ with f_x's constant −10 instead of +10.
fn wb_exact(t: f64) -> [f64; 6] {
    let mut w = wa_exact(t);
    w[0] -= 20.0;
    w
}

/// Every bundled file that states the bulb's tasks states the paper's (Section 5, Example 1)
/// at t_k = k·5 s/500: the scenes (`bulb.toml`, `bulb_approach.toml`) and the printed grasp's
/// contacts file. The tests and benches take the bulb's tasks from `examples/bulb.toml`, so
/// this ties them to the paper's formulas as well.
#[test]
fn the_bundled_bulb_files_state_the_papers_tasks() {
    let examples = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let none = grasplan::files::scene::SceneOverrides::default();
    let scene_tasks = |name: &str| {
        grasplan::files::scene::load_scene(&examples.join(name), &none)
            .unwrap()
            .problem
            .tasks
    };
    let contacts =
        grasplan::files::contacts::load_contacts(&examples.join("contacts/bulb_grasp_a.toml"))
            .unwrap()
            .tasks;
    let files = [
        ("bulb.toml", scene_tasks("bulb.toml")),
        ("bulb_approach.toml", scene_tasks("bulb_approach.toml")),
        ("contacts/bulb_grasp_a.toml", contacts),
    ];
    for (file, tasks) in &files {
        assert!(!tasks.is_empty(), "{file}");
        for (task, exact) in tasks
            .iter()
            .zip([wa_exact as fn(f64) -> [f64; 6], wb_exact])
        {
            assert_eq!(task.samples().len(), 500, "{file}");
            for (k, s) in task.samples().iter().enumerate() {
                let t = k as f64 * 5.0 / 500.0;
                assert_eq!(s.at, SampleAt::Time(t), "{file}");
                for (c, v) in exact(t).iter().enumerate() {
                    assert!(
                        (s.wrench[c] - v).abs() < 1e-13,
                        "{file}, task {}, k = {k}, component {c}: {} vs {v}",
                        task.name(),
                        s.wrench[c]
                    );
                }
            }
        }
    }
    assert_eq!(files[0].1.len(), 2);
    assert_eq!(files[1].1.len(), 2);
}

#[test]
fn paper_formulas_parse_and_sample_at_k_t_over_k() {
    let task = Task::from_formulas("w_a", WA, 5.0, 500).unwrap();
    assert_eq!(task.samples().len(), 500);
    for k in [0usize, 1, 37, 250, 499] {
        let s = task.samples()[k];
        let t = k as f64 * 5.0 / 500.0;
        assert_eq!(s.at, SampleAt::Time(t));
        for (c, v) in wa_exact(t).iter().enumerate() {
            assert!((s.wrench[c] - v).abs() < 1e-13, "k={k} component {c}");
        }
    }
    // Known values at t = 0: [10.5, 0, 2, sin 1, 0, cos 1].
    let w0 = task.samples()[0].wrench;
    let want = [10.5, 0.0, 2.0, 1f64.sin(), 0.0, 1f64.cos()];
    for c in 0..6 {
        assert!((w0[c] - want[c]).abs() < 1e-15);
    }
    assert!(matches!(task.kind(), TaskKind::Formulas(_)));
}

#[test]
fn the_pi_symbol_and_uppercase_pi_are_accepted() {
    let f = ["0.5*cos(2.4*π*t) - 10", "PI", "pi", "0", "0", "0"];
    let task = Task::from_formulas("w", f, 5.0, 4).unwrap();
    let w = task.samples()[1].wrench; // t = 1.25
    assert!((w[0] - (0.5 * (2.4 * PI * 1.25).cos() - 10.0)).abs() < 1e-13);
    assert!((w[1] - PI).abs() < 1e-15 && (w[2] - PI).abs() < 1e-15);
}

#[test]
fn formula_errors_name_the_component() {
    let mut f = WA;
    f[3] = "cos(sin(1.2*pi*t)";
    match Task::from_formulas("w", f, 5.0, 10) {
        Err(TaskError::Parse { component, .. }) => assert_eq!(component, "mx"),
        other => panic!("{other:?}"),
    }
    let mut f = WA;
    f[1] = "2*x + t";
    assert_eq!(
        Task::from_formulas("w", f, 5.0, 10).unwrap_err(),
        TaskError::UnknownVariable {
            component: "fy",
            variable: "x".into()
        }
    );
    assert_eq!(
        Task::from_formulas("w", WA, 5.0, 0).unwrap_err(),
        TaskError::ZeroSamples
    );
    assert!(matches!(
        Task::from_formulas("w", WA, -1.0, 3),
        Err(TaskError::BadPeriod(_))
    ));
    let mut f = WA;
    f[5] = "1/t";
    assert!(matches!(
        Task::from_formulas("w", f, 5.0, 3),
        Err(TaskError::NonFinite {
            component: "mz",
            ..
        })
    ));
}

#[test]
fn csv_tables_read_rows_in_order() {
    let text = "t,fx,fy,fz,mx,my,mz\n0,1,2,3,4,5,6\n0.5, -1, 0, 0, 0, 0, 1e-3\n";
    let task = Task::from_csv_str("table", text).unwrap();
    assert_eq!(task.samples().len(), 2);
    assert_eq!(task.samples()[1].at, SampleAt::Time(0.5));
    assert_eq!(task.samples()[0].wrench[5], 6.0);
}

#[test]
fn csv_errors_carry_line_numbers() {
    assert!(matches!(
        Task::from_csv_str("x", "0,1,2,3,4,5,6\n"),
        Err(TaskError::CsvHeader { .. })
    ));
    assert_eq!(
        Task::from_csv_str("x", "t,fx,fy,fz,mx,my,mz\n").unwrap_err(),
        TaskError::Empty
    );
    match Task::from_csv_str("x", "t,fx,fy,fz,mx,my,mz\n0,1,2,3,4,5,6\n1,1,abc,3,4,5,6\n") {
        Err(TaskError::Csv { line, message }) => {
            assert_eq!(line, 3);
            assert!(message.contains("fy"), "{message}");
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        Task::from_csv_str("x", "t,fx,fy,fz,mx,my,mz\n0,1,2\n"),
        Err(TaskError::Csv { line: 2, .. })
    ));
    assert!(matches!(
        Task::from_csv_str("x", "t,fx,fy,fz,mx,my,mz\n0,1,2,3,4,5,inf\n"),
        Err(TaskError::Csv { line: 2, .. })
    ));
}

#[test]
fn a_wrench_box_has_64_distinct_vertices_in_bit_order() {
    let lo = [-2.0, -1.0, -3.0, -1.0, -1.0, -1.0];
    let hi = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0];
    let task = Task::from_box("W_a", lo, hi).unwrap();
    let s = task.samples();
    assert_eq!(s.len(), 64);
    for i in 0..64 {
        for j in 0..i {
            assert!(s[i].wrench != s[j].wrench);
        }
        assert_eq!(s[i].at, SampleAt::Vertex(i));
    }
    assert_eq!(s[0].wrench.as_slice(), lo);
    assert_eq!(s[63].wrench.as_slice(), hi);
    assert_eq!(s[1].wrench[0], 1.0); // bit 0 = f_x
    assert_eq!(s[32].wrench[5], 1.0); // bit 5 = m_z
}

#[test]
fn bad_boxes_and_vertex_lists_are_errors() {
    let mut lo = [-1.0; 6];
    let hi = [1.0; 6];
    lo[2] = 2.0;
    assert_eq!(
        Task::from_box("b", lo, hi).unwrap_err(),
        TaskError::InvertedLimits {
            component: "fz",
            lo: 2.0,
            hi: 1.0
        }
    );
    lo[2] = f64::NAN;
    assert!(matches!(
        Task::from_box("b", lo, hi),
        Err(TaskError::NonFinite {
            component: "fz",
            ..
        })
    ));
    assert_eq!(
        Task::from_vertices("v", vec![]).unwrap_err(),
        TaskError::Empty
    );
}

#[test]
fn samples_from_arrays_are_the_table_of_the_same_rows() {
    let csv = "t,fx,fy,fz,mx,my,mz\n0,1,2,3,4,5,6\n0.5,-1,0,0,0,0,1e-3\n";
    let table = Task::from_csv_str("lift", csv).unwrap();
    let rows = vec![
        (0.0, [1.0, 2.0, 3.0, 4.0, 5.0, 6.0].into()),
        (0.5, [-1.0, 0.0, 0.0, 0.0, 0.0, 1e-3].into()),
    ];
    let arrays = Task::from_samples("lift", rows).unwrap();
    assert_eq!(arrays.samples(), table.samples());
    assert!(matches!(arrays.kind(), TaskKind::Table));
    assert_eq!(
        Task::from_samples("x", vec![]).unwrap_err(),
        TaskError::Empty
    );
    let nan = vec![
        (0.0, [0.0; 6].into()),
        (0.1, [0.0, 0.0, f64::NAN, 0.0, 0.0, 0.0].into()),
    ];
    let e = Task::from_samples("x", nan).unwrap_err();
    assert_eq!(
        e,
        TaskError::NonFinite {
            component: "fz",
            at: "sample 1 (t = 0.1)".into()
        }
    );
    let e = Task::from_samples("x", vec![(f64::INFINITY, [0.0; 6].into())]).unwrap_err();
    assert!(
        matches!(e, TaskError::NonFinite { component: "t", .. }),
        "{e}"
    );
}
