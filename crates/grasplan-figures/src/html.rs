//! The interactive 3-D view: one self-contained HTML file drawn from a [`ViewData`].
//!
//! [`view_html`] writes a single document with its CSS, its JavaScript and the scene data
//! (as JSON in a `<script type="application/json" id="grasplan-view-data">` element) inline.
//! Nothing is fetched when the page is viewed: no network, no fonts, no other file; it opens
//! offline from disk in any current browser.
//!
//! The viewer (in `src/viewer/`, embedded at build time) is this crate's own code. It draws
//! with Canvas 2D: depth-sorted triangles (painter's algorithm; closed meshes cull their back
//! faces) with Lambert shading, smooth across edges under 40° (Gouraud, as exact linear
//! gradients), so the picture is the same with or without a GPU (headless browsers, remote
//! desktops) and needs no shader. It shows the object's parts,
//! the hand (palm, axle and links as shaded thick lines, translucent fingertips), the
//! contacts with their inward-normal arrows and friction cones, an axis triad of F_O and a
//! panel: the scene, a task selector, the best grasps with rank, id and Q ("cannot hold" when
//! a grasp cannot), the placement.
//!
//! Controls: drag to orbit, shift- or right-drag to pan, wheel or pinch to zoom, double-click
//! or `R` to reset, `←`/`→` for the grasp, `↑`/`↓` for the task, `P` to fold the panel. The address
//! `view.html#task=N&grasp=M` (both counted from 1; the task may be given by name) opens a
//! given grasp, and the address follows the selection.
//!
//! Status, for people and tests: the body's `data-rendered` becomes `"1"` after the first
//! complete frame; `data-errors` counts script errors (uncaught errors, unhandled promise
//! rejections, `console.error`, problems found in the data), whose messages are paragraphs of
//! the hidden `#errors` element; `data-task` and `data-grasp` name the selection (from 1),
//! `data-frames` the frames drawn so far, `data-triangles` the triangles of the last one and
//! `data-part-colors` the object parts' colours (in part order).

use crate::view::ViewData;

/// The page skeleton, with `{{name}}` slots filled by [`view_html`].
const TEMPLATE: &str = include_str!("viewer/index.html");
/// The page's style sheet.
const VIEWER_CSS: &str = include_str!("viewer/viewer.css");
/// The error recorder, run before the viewer.
const STATUS_JS: &str = include_str!("viewer/status.js");
/// The viewer: data checks, renderer, panel, interaction.
const VIEWER_JS: &str = include_str!("viewer/viewer.js");

/// One self-contained HTML document that shows `view` in 3-D (see the [module docs](self)).
///
/// The document needs nothing else to display: write it to a file (e.g. `view.html`) and
/// open it. Text from the data (names, placements) cannot break out of the data element:
/// every `<` of the JSON is written `\u003c`.
pub fn view_html(view: &ViewData) -> String {
    let data = script_safe_json(view);
    let title = format!("grasplan \u{2014} {}", escape_html(&view.scene));
    fill_template(TEMPLATE, |slot| match slot {
        "title" => Some(title.as_str()),
        "css" => Some(VIEWER_CSS),
        "status_js" => Some(STATUS_JS),
        "data" => Some(data.as_str()),
        "viewer_js" => Some(VIEWER_JS),
        _ => None,
    })
}

/// The JSON of `view`, safe inside a `<script>` element: `<` appears in JSON only inside
/// strings, where `\u003c` means the same, so no `</script>` or `<!--` can occur.
fn script_safe_json(view: &ViewData) -> String {
    // Serialising these plain structs (strings, numbers, lists; no maps) cannot fail; a
    // non-finite number becomes `null`, which the viewer reports by field.
    let json = serde_json::to_string(view).expect("ViewData serialises to JSON");
    json.replace('<', "\\u003c")
}

/// `text` with the characters that are markup in HTML text written as entities.
fn escape_html(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            _ => out.push(c),
        }
    }
    out
}

/// `template` with each `{{name}}` replaced by `value(name)`, in one pass (a value is never
/// searched for slots). A slot with no value stays as it is.
fn fill_template<'a>(template: &str, value: impl Fn(&str) -> Option<&'a str>) -> String {
    let mut out = String::with_capacity(template.len() + 64 * 1024);
    let mut rest = template;
    while let Some(start) = rest.find("{{") {
        let Some(len) = rest[start + 2..].find("}}") else {
            break;
        };
        let name = &rest[start + 2..start + 2 + len];
        out.push_str(&rest[..start]);
        match value(name) {
            Some(v) => out.push_str(v),
            None => out.push_str(&rest[start..start + 4 + len]),
        }
        rest = &rest[start + 4 + len..];
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::view::{MeshView, TaskView, VIEW_SCHEMA};

    fn tetrahedron(name: &str) -> MeshView {
        MeshView {
            name: name.to_owned(),
            vertices: vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [0.0, 0.0, 1.0],
            ],
            triangles: vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]],
        }
    }

    fn view_named(scene: &str) -> ViewData {
        ViewData {
            schema: VIEW_SCHEMA.to_owned(),
            scene: scene.to_owned(),
            length_unit: "mm".to_owned(),
            object: vec![tetrahedron(scene)],
            center: [0.25, 0.25, 0.25],
            radius: 1.0,
            tasks: vec![TaskView {
                name: scene.to_owned(),
                kind: "box".to_owned(),
                grasps: vec![],
            }],
        }
    }

    /// The text of the element `<script ... id="ID">…</script>`.
    fn script_text<'a>(html: &'a str, id: &str) -> &'a str {
        let open = format!("id=\"{id}\">");
        let start = html.find(&open).expect("the data element") + open.len();
        let len = html[start..].find("</script>").expect("its end");
        &html[start..start + len]
    }

    #[test]
    fn the_embedded_json_reads_back_as_the_view() {
        let view = view_named("bulb");
        let html = view_html(&view);
        let back: ViewData =
            serde_json::from_str(script_text(&html, "grasplan-view-data")).unwrap();
        assert_eq!(back, view);
    }

    #[test]
    fn a_name_cannot_break_out_of_the_data_element() {
        let hostile = "x</script><script>alert(1)</script><!--";
        let view = view_named(hostile);
        let html = view_html(&view);
        // Three scripts: the status recorder, the data, the viewer; the name adds none.
        assert_eq!(html.matches("<script").count(), 3);
        assert_eq!(html.matches("</script>").count(), 3);
        assert!(!html.contains("<!--"));
        let back: ViewData =
            serde_json::from_str(script_text(&html, "grasplan-view-data")).unwrap();
        assert_eq!(back.scene, hostile);
        assert!(html.contains(
            "<title>grasplan \u{2014} x&lt;/script&gt;&lt;script&gt;alert(1)&lt;/script&gt;&lt;!--</title>"
        ));
    }

    #[test]
    fn the_embedded_code_cannot_end_its_own_element() {
        for (name, code) in [("viewer.js", VIEWER_JS), ("status.js", STATUS_JS)] {
            assert!(!code.to_ascii_lowercase().contains("</script"), "{name}");
            assert!(!code.contains("<!--"), "{name}");
        }
        assert!(!VIEWER_CSS.to_ascii_lowercase().contains("</style"));
    }

    #[test]
    fn every_slot_of_the_template_is_filled() {
        let view = view_named("{{css}} {{data}}");
        let html = view_html(&view);
        // Only the scene name's own braces remain (in the title and the data): no slot of
        // the template is left unfilled and no value was searched for slots.
        let in_data = script_safe_json(&view).matches("{{css}}").count();
        assert!(in_data > 0);
        assert_eq!(html.matches("{{css}}").count(), 1 + in_data);
        for slot in ["{{title}}", "{{status_js}}", "{{viewer_js}}"] {
            assert!(!html.contains(slot), "{slot}");
        }
    }

    #[test]
    fn template_filling_is_one_pass_and_keeps_unknown_slots() {
        let filled = fill_template("a {{x}} b {{y}} c {{", |slot| match slot {
            "x" => Some("{{y}}"),
            _ => None,
        });
        assert_eq!(filled, "a {{y}} b {{y}} c {{");
    }

    #[test]
    fn html_escaping_covers_markup_characters() {
        assert_eq!(escape_html("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&#39;");
    }
}
