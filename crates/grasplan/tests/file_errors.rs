//! Errors in input files name the line of the value in error (in the element it belongs to,
//! not the first key of that name in the file), and numbers that would overflow or sizes
//! that would not end are rejected at load with the field named
//! (`grasplan::files::limits`).

use grasplan::files::contacts::load_contacts;
use grasplan::files::hand::parse_hand;
use grasplan::files::scene::{load_scene, SceneOverrides};
use grasplan::files::{FileError, LengthUnit};
use std::path::{Path, PathBuf};

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

fn read(name: &str) -> String {
    std::fs::read_to_string(examples().join(name)).unwrap()
}

/// The 1-based line of the `n`-th (0-based) line of `text` that starts with `prefix`.
fn nth_line(text: &str, prefix: &str, n: usize) -> usize {
    text.lines()
        .enumerate()
        .filter(|(_, l)| l.trim_start().starts_with(prefix))
        .nth(n)
        .map(|(i, _)| i + 1)
        .unwrap_or_else(|| panic!("no {n}-th line starting with {prefix:?}"))
}

/// Replaces the `n`-th occurrence of `from` in `text`.
fn replace_nth(text: &str, from: &str, to: &str, n: usize) -> String {
    let (at, _) = text
        .match_indices(from)
        .nth(n)
        .unwrap_or_else(|| panic!("no {n}-th {from:?}"));
    format!("{}{to}{}", &text[..at], &text[at + from.len()..])
}

/// Writes `text` as a scene beside the examples' hands and meshes (in a temporary copy of
/// the folder's hand) and loads it.
fn load_scene_text(text: &str) -> Result<grasplan::files::scene::Scene, FileError> {
    let dir = tempfile::tempdir().unwrap().keep();
    std::fs::create_dir_all(dir.join("hands")).unwrap();
    std::fs::write(
        dir.join("hands/paper_hand.toml"),
        read("hands/paper_hand.toml"),
    )
    .unwrap();
    let path = dir.join("scene.toml");
    std::fs::write(&path, text).unwrap();
    load_scene(&path, &SceneOverrides::default())
}

fn load_contacts_text(text: &str) -> Result<grasplan::files::contacts::ContactSet, FileError> {
    let dir = tempfile::tempdir().unwrap().keep();
    let path = dir.join("contacts.toml");
    std::fs::write(&path, text).unwrap();
    load_contacts(&path)
}

#[test]
fn an_error_in_the_second_task_names_the_line_of_its_value() {
    let text = replace_nth(&read("bulb.toml"), "period = 5", "period = -5", 1);
    let err = load_scene_text(&text).unwrap_err();
    assert_eq!(err.field.as_deref(), Some("task[1] (`b`).period"), "{err}");
    assert_eq!(err.line, Some(nth_line(&text, "period", 1)), "{err}");
}

#[test]
fn an_error_in_the_second_placement_set_names_its_line() {
    let bulb = read("bulb.toml");
    let second = "[[placements]]\nname = \"disc\"\n\
                  patch = { kind = \"disc\", center = [0, 0, 10], u = [0, 0, 0], v = [0, 1, 0],\n\
                  o = [0, 1, 0], t = [1, 0, 0], n = [0, 0, -1] }\n\
                  phi = { values = [0] }\npsi = { values = [0] }\ntheta = { values = [0] }\n\n[search]";
    let text = bulb.replacen("[search]", second, 1);
    let err = load_scene_text(&text).unwrap_err();
    assert_eq!(err.field.as_deref(), Some("placements[1].patch.u"), "{err}");
    assert_eq!(err.line, Some(nth_line(&text, "patch", 1)), "{err}");
}

#[test]
fn an_error_in_the_second_finger_names_its_line() {
    let hand = read("hands/paper_hand.toml");
    let text = replace_nth(&hand, "axis = [0, 1, 0]", "axis = [0, 0, 0]", 1);
    let err = parse_hand(Path::new("hand.toml"), &text, LengthUnit::Millimetre).unwrap_err();
    assert_eq!(
        err.field.as_deref(),
        Some("finger[1].joint[0].axis"),
        "{err}"
    );
    assert_eq!(err.line, Some(nth_line(&text, "axis", 1)), "{err}");
}

#[test]
fn an_error_in_the_second_contact_names_the_line_of_its_value() {
    let contacts = read("contacts/bulb_grasp_a.toml");
    let text = replace_nth(&contacts, "normal = [", "normal = [2, ", 1);
    let err = load_contacts_text(&text).unwrap_err();
    assert_eq!(err.field.as_deref(), Some("contact[1].normal"), "{err}");
    assert_eq!(err.line, Some(nth_line(&text, "normal", 1)), "{err}");
}

#[test]
fn a_contact_position_that_overflows_is_rejected_at_load_naming_the_field() {
    let contacts = read("contacts/bulb_grasp_a.toml");
    let text = replace_nth(&contacts, "position = [6.764,", "position = [-1e308,", 1);
    let err = load_contacts_text(&text).unwrap_err();
    assert_eq!(
        err.field.as_deref(),
        Some("contact[1].position[0]"),
        "{err}"
    );
    assert_eq!(err.line, Some(nth_line(&text, "position", 1)), "{err}");
    assert!(err.message.contains("out of range"), "{err}");
}

#[test]
fn a_friction_coefficient_that_overflows_is_rejected_at_load() {
    let contacts = read("contacts/bulb_grasp_a.toml");
    let text = replace_nth(&contacts, "mu = 0.2", "mu = 1e308", 2);
    let err = load_contacts_text(&text).unwrap_err();
    assert_eq!(err.line, Some(nth_line(&text, "mu", 2)), "{err}");
    assert!(err.to_string().contains("contacts.toml"), "{err}");
}

#[test]
fn a_formula_whose_values_overflow_is_rejected_naming_its_component() {
    let text = read("bulb.toml").replacen("\"sin(sin(1.2*pi*t))\"", "\"1000000000000*t\"", 1);
    let err = load_scene_text(&text).unwrap_err();
    assert_eq!(
        err.field.as_deref(),
        Some("task[0] (`a`).wrench[4]"),
        "{err}"
    );
    assert!(err.message.contains("out of range"), "{err}");
}

#[test]
fn non_finite_and_huge_numbers_in_a_scene_are_rejected_with_field_and_line() {
    for (from, to, n, field) in [
        (
            "radius = 20 }",
            "radius = inf }",
            0,
            "object.part[0].shape.radius",
        ),
        ("f_max = 10", "f_max = 1e308", 0, "contact.f_max"),
        ("step = 15 }", "step = nan }", 0, "placements[0].theta.step"),
        (
            "samples = 500",
            "samples = 9223372036854775807",
            1,
            "task[1].samples",
        ),
    ] {
        let text = replace_nth(&read("bulb.toml"), from, to, n);
        let err = load_scene_text(&text).unwrap_err();
        assert_eq!(err.field.as_deref(), Some(field), "{to}: {err}");
        let line = text.lines().position(|l| l.contains(to)).unwrap() + 1;
        assert_eq!(err.line, Some(line), "{to}: {err}");
    }
}

#[test]
fn sizes_beyond_the_limits_are_rejected_at_load() {
    // Samples: 10⁶ + 1.
    let text = replace_nth(&read("bulb.toml"), "samples = 500", "samples = 1000001", 0);
    let err = load_scene_text(&text).unwrap_err();
    assert_eq!(err.field.as_deref(), Some("task[0] (`a`).samples"), "{err}");
    // Placements: 901 × 3600 × 9 (each grid within its own limit).
    let text = read("bulb.toml")
        .replacen("step = 22.5, include_stop", "step = 0.1, include_stop", 1)
        .replacen(
            "psi = { start = 0, stop = 360, step = 45 }",
            "psi = { start = 0, stop = 360, step = 0.1 }",
            1,
        );
    let err = load_scene_text(&text).unwrap_err();
    assert_eq!(err.field.as_deref(), Some("placements[0]"), "{err}");
    assert!(err.message.contains("limit"), "{err}");
    // Cone edges.
    let text = read("bulb.toml").replacen("edges = 10", "edges = 100000", 1);
    let err = load_scene_text(&text).unwrap_err();
    assert_eq!(err.field.as_deref(), Some("contact.edges"), "{err}");
}
