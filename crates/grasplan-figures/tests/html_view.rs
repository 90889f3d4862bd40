//! The interactive view in a real browser: the page is self-contained, loads in headless
//! Chromium with no script error, draws a frame that is not blank, and honours the address
//! `view.html#task=N&grasp=M`.
//!
//! Chromium is the file `GRASPLAN_CHROMIUM` names, else `/usr/bin/chromium` or `chromium` /
//! `chromium-browser` on `PATH` (Debian's `chromium` package; CI installs it). Without it the
//! browser tests pass with a `*** SKIPPED` line written straight to stderr (not captured by
//! the test harness, so every run shows it), unless `GRASPLAN_REQUIRE_BROWSER=1`, which makes
//! them fail (CI sets it). The
//! screenshot and its page are kept as `target/tmp/html_view.png` and `.html`.

use std::collections::HashMap;
use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use grasplan_figures::html::view_html;
use grasplan_figures::view::{
    ContactView, GraspView, HandView, MeshView, TaskView, ViewData, VIEW_SCHEMA,
};

// ------------------------------------------------------------------ the fixture

/// The bulb of the paper's Example 1 in mm: a ball S of radius 20 about the origin on a
/// frustum base F along −z; the paper's three-finger hand approaching along the palm normal.
const SPHERE_RADIUS: f64 = 20.0;
const TIP_RADIUS: f64 = 4.0;
const MU: f64 = 0.2;
const ARROW_LENGTH: f64 = 14.0;

type Vec3 = [f64; 3];

fn add(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn scale(a: Vec3, s: f64) -> Vec3 {
    [a[0] * s, a[1] * s, a[2] * s]
}

fn norm(a: Vec3) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// A ball as a closed UV mesh (one vertex at each pole), counter-clockwise from outside.
fn ball(name: &str, center: Vec3, radius: f64, slices: u32, stacks: u32) -> MeshView {
    let mut vertices = vec![add(center, [0.0, 0.0, radius])];
    for i in 1..stacks {
        let polar = std::f64::consts::PI * f64::from(i) / f64::from(stacks);
        for j in 0..slices {
            let azimuth = 2.0 * std::f64::consts::PI * f64::from(j) / f64::from(slices);
            let dir = [
                polar.sin() * azimuth.cos(),
                polar.sin() * azimuth.sin(),
                polar.cos(),
            ];
            vertices.push(add(center, scale(dir, radius)));
        }
    }
    vertices.push(add(center, [0.0, 0.0, -radius]));
    let south = vertices.len() as u32 - 1;
    let ring = |i: u32, j: u32| 1 + (i - 1) * slices + j % slices;
    let mut triangles = Vec::new();
    for j in 0..slices {
        triangles.push([0, ring(1, j), ring(1, j + 1)]);
        triangles.push([south, ring(stacks - 1, j + 1), ring(stacks - 1, j)]);
    }
    for i in 1..stacks - 1 {
        for j in 0..slices {
            let (a, b) = (ring(i, j), ring(i, j + 1));
            let (c, d) = (ring(i + 1, j), ring(i + 1, j + 1));
            triangles.push([a, c, d]);
            triangles.push([a, d, b]);
        }
    }
    MeshView {
        name: name.to_owned(),
        vertices,
        triangles,
    }
}

/// A closed frustum along the unit `axis` from `base` (radius `r0`) to `base + h axis`
/// (radius `r1`), with both caps, counter-clockwise from outside.
fn frustum(name: &str, base: Vec3, axis: Vec3, h: f64, r0: f64, r1: f64, slices: u32) -> MeshView {
    let helper = if axis[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let u = {
        let c = cross(axis, helper);
        scale(c, 1.0 / norm(c))
    };
    let v = cross(axis, u);
    let top = add(base, scale(axis, h));
    let mut vertices = Vec::new();
    for j in 0..slices {
        let a = 2.0 * std::f64::consts::PI * f64::from(j) / f64::from(slices);
        let radial = add(scale(u, a.cos()), scale(v, a.sin()));
        vertices.push(add(base, scale(radial, r0)));
        vertices.push(add(top, scale(radial, r1)));
    }
    vertices.push(base);
    vertices.push(top);
    let (bottom_centre, top_centre) = (2 * slices, 2 * slices + 1);
    let mut triangles = Vec::new();
    for j in 0..slices {
        let k = (j + 1) % slices;
        let (b0, t0, b1, t1) = (2 * j, 2 * j + 1, 2 * k, 2 * k + 1);
        triangles.push([b0, b1, t1]);
        triangles.push([b0, t1, t0]);
        triangles.push([bottom_centre, b1, b0]);
        triangles.push([top_centre, t0, t1]);
    }
    MeshView {
        name: name.to_owned(),
        vertices,
        triangles,
    }
}

fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Rotation about +z by `angle` (rad).
fn yaw(angle: f64) -> impl Fn(Vec3) -> Vec3 {
    let (s, c) = angle.sin_cos();
    move |p: Vec3| [c * p[0] - s * p[1], s * p[0] + c * p[1], p[2]]
}

fn moved(mesh: &MeshView, f: &impl Fn(Vec3) -> Vec3) -> MeshView {
    MeshView {
        name: mesh.name.clone(),
        vertices: mesh.vertices.iter().map(|&p| f(p)).collect(),
        triangles: mesh.triangles.clone(),
    }
}

/// The hand with its palm at (−20, 0, 0), seen from the object turned by `yaw_deg` about z;
/// the finger contacts are the paper's optimum of task a (README, `plan examples/bulb.toml`).
fn grasp(id: usize, rank: usize, q: Option<f64>, yaw_deg: f64) -> GraspView {
    let turn = yaw(yaw_deg.to_radians());
    let contacts_at = [
        [6.764, 0.0, 18.821],
        [6.764, -16.3, -9.411],
        [6.764, 16.3, -9.411],
    ];
    let mut contacts = Vec::new();
    let mut links = Vec::new();
    let mut tips = Vec::new();
    for (i, &c) in contacts_at.iter().enumerate() {
        let outward = scale(c, 1.0 / norm(c));
        let side = {
            let s = [0.0, c[1], c[2]];
            scale(s, 1.0 / norm(s))
        };
        let tip_centre = add(c, scale(outward, TIP_RADIUS));
        links.push(
            [
                add([-21.0, 0.0, 0.0], scale(side, 11.0)),
                add([-8.0, 0.0, 0.0], scale(side, 30.0)),
                tip_centre,
            ]
            .map(&turn)
            .to_vec(),
        );
        tips.push(moved(
            &ball(
                &format!("finger {} tip", i + 1),
                tip_centre,
                TIP_RADIUS,
                16,
                8,
            ),
            &turn,
        ));
        contacts.push(ContactView {
            by: format!("finger {}", i + 1),
            position: turn(c),
            normal: turn(scale(outward, -1.0)),
            cone_half_angle: MU.atan(),
            arrow_length: ARROW_LENGTH,
        });
    }
    contacts.push(ContactView {
        by: "palm".to_owned(),
        position: turn([-SPHERE_RADIUS, 0.0, 0.0]),
        normal: turn([1.0, 0.0, 0.0]),
        cone_half_angle: MU.atan(),
        arrow_length: ARROW_LENGTH,
    });
    let palm = frustum(
        "palm",
        [-22.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        2.0,
        12.0,
        12.0,
        32,
    );
    GraspView {
        id,
        rank,
        q,
        placement: format!("sphere S: φ = 0°, ψ = {yaw_deg:.0}°, θ = 0°"),
        hand: HandView {
            palm: moved(&palm, &turn),
            axle: [turn([-50.0, 0.0, 0.0]), turn([-22.0, 0.0, 0.0])],
            links,
            link_radius: 1.6,
            tips,
            bodies: Vec::new(),
        },
        contacts,
    }
}

fn bulb_view() -> ViewData {
    let object = vec![
        ball("sphere S", [0.0; 3], SPHERE_RADIUS, 40, 20),
        frustum(
            "frustum F",
            [0.0, 0.0, -15.0],
            [0.0, 0.0, -1.0],
            27.0,
            (SPHERE_RADIUS.powi(2) - 15.0_f64.powi(2)).sqrt(),
            8.0,
            40,
        ),
    ];
    let tasks = vec![
        TaskView {
            name: "a".to_owned(),
            kind: "trajectory".to_owned(),
            grasps: vec![
                grasp(12, 1, Some(0.7766), 0.0),
                grasp(0, 2, Some(1.0976), 180.0),
                grasp(40, 3, Some(1.2412), 90.0),
            ],
        },
        TaskView {
            name: "b".to_owned(),
            kind: "trajectory".to_owned(),
            grasps: vec![
                grasp(0, 1, Some(0.7706), 180.0),
                grasp(12, 2, Some(1.1032), 0.0),
                grasp(57, 3, None, 270.0),
            ],
        },
        TaskView {
            name: "c".to_owned(),
            kind: "box".to_owned(),
            grasps: vec![],
        },
    ];
    // The ball about every drawn point.
    let mut points: Vec<Vec3> = object.iter().flat_map(|m| m.vertices.clone()).collect();
    for g in tasks.iter().flat_map(|t| &t.grasps) {
        points.extend(g.hand.palm.vertices.iter().copied());
        points.extend(g.hand.axle);
        points.extend(g.hand.tips.iter().flat_map(|m| m.vertices.clone()));
    }
    let (lo, hi) = points.iter().fold(
        ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]),
        |(lo, hi), p| {
            (
                [lo[0].min(p[0]), lo[1].min(p[1]), lo[2].min(p[2])],
                [hi[0].max(p[0]), hi[1].max(p[1]), hi[2].max(p[2])],
            )
        },
    );
    let center = scale(add(lo, hi), 0.5);
    let radius = points
        .iter()
        .map(|&p| norm(add(p, scale(center, -1.0))))
        .fold(0.0, f64::max);
    ViewData {
        schema: VIEW_SCHEMA.to_owned(),
        scene: "bulb <Example 1> & base".to_owned(),
        length_unit: "mm".to_owned(),
        object,
        center,
        radius,
        tasks,
    }
}

// ------------------------------------------------------------------ the page alone

#[test]
fn the_page_is_self_contained() {
    let html = view_html(&bulb_view()).to_ascii_lowercase();
    for needle in [
        "http://",
        "https://",
        "//cdn",
        "src=",
        "href=",
        "<link",
        "@import",
        "url(",
        "fetch(",
        "xmlhttprequest",
        "import(",
        "websocket",
    ] {
        assert!(
            !html.contains(needle),
            "the page refers to something outside itself: {needle:?}"
        );
    }
}

// ------------------------------------------------------------------ the browser

/// How long one browser run may take before the test fails.
const BROWSER_TIMEOUT: Duration = Duration::from_secs(60);
/// Virtual time the page gets to load and draw before the DOM or screenshot is taken [ms].
const VIRTUAL_TIME_BUDGET_MS: u32 = 5000;
const WINDOW: (u32, u32) = (1200, 800);

fn chromium() -> Option<PathBuf> {
    if let Some(chosen) = std::env::var_os("GRASPLAN_CHROMIUM") {
        let chosen = PathBuf::from(chosen);
        return chosen.is_file().then_some(chosen);
    }
    let fixed = Path::new("/usr/bin/chromium");
    if fixed.is_file() {
        return Some(fixed.to_owned());
    }
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .flat_map(|dir| ["chromium", "chromium-browser"].map(|name| dir.join(name)))
        .find(|candidate| candidate.is_file())
}

/// The browser, or `None` (with a notice) when it is missing and not required.
fn browser_or_skip(test: &str) -> Option<PathBuf> {
    match chromium() {
        Some(path) => Some(path),
        None if std::env::var("GRASPLAN_REQUIRE_BROWSER").as_deref() == Ok("1") => panic!(
            "{test}: GRASPLAN_REQUIRE_BROWSER=1 but no Chromium was found (GRASPLAN_CHROMIUM, \
             /usr/bin/chromium, or chromium / chromium-browser on PATH); install Debian's \
             `chromium` package"
        ),
        None => {
            // Written to the process's stderr itself rather than through `eprintln!`, which
            // the test harness captures and shows only for failing tests: a skip must be
            // seen in every run, interactive or logged.
            use std::io::Write;
            let _ = writeln!(
                std::io::stderr().lock(),
                "\n*** SKIPPED {test}: no Chromium found, the page was NOT checked in a browser \
                 (install Debian's `chromium` package or set GRASPLAN_CHROMIUM=PATH; \
                 GRASPLAN_REQUIRE_BROWSER=1 makes this a failure, as in CI) ***"
            );
            None
        }
    }
}

/// The page written to a fresh directory, with its `file:` URL.
struct Page {
    dir: tempfile::TempDir,
    url: String,
}

fn write_page(view: &ViewData) -> Page {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("view.html");
    std::fs::write(&path, view_html(view)).unwrap();
    let url = format!("file://{}", path.display());
    Page { dir, url }
}

/// Runs headless Chromium with `extra` arguments on `url`, in a fresh profile; returns its
/// standard output. Fails the test when the browser fails or outlives [`BROWSER_TIMEOUT`].
fn run_browser(browser: &Path, work: &Path, extra: &[String], url: &str) -> String {
    let profile = tempfile::tempdir_in(work).unwrap();
    let out_path = work.join("browser.stdout");
    let err_path = work.join("browser.stderr");
    let mut command = Command::new(browser);
    command
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--no-default-browser-check",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--disable-extensions",
            "--hide-scrollbars",
            "--force-device-scale-factor=1",
            "--force-color-profile=srgb",
        ])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .arg(format!("--virtual-time-budget={VIRTUAL_TIME_BUDGET_MS}"))
        .args(extra)
        .arg(url)
        .stdin(Stdio::null())
        .stdout(File::create(&out_path).unwrap())
        .stderr(File::create(&err_path).unwrap());
    // Its own process group, so that a timeout ends the browser's helper processes too.
    #[cfg(unix)]
    std::os::unix::process::CommandExt::process_group(&mut command, 0);
    let mut child = command.spawn().unwrap_or_else(|e| {
        panic!("could not start {}: {e}", browser.display());
    });
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break status;
        }
        if start.elapsed() > BROWSER_TIMEOUT {
            #[cfg(unix)]
            let _ = Command::new("kill")
                .args(["-KILL", "--", &format!("-{}", child.id())])
                .status();
            let _ = child.kill();
            let _ = child.wait();
            panic!(
                "{} {extra:?} {url} did not finish in {BROWSER_TIMEOUT:?}; its stderr:\n{}",
                browser.display(),
                std::fs::read_to_string(&err_path).unwrap_or_default()
            );
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let stderr = std::fs::read_to_string(&err_path).unwrap_or_default();
    assert!(
        status.success(),
        "{} {extra:?} {url} failed ({status}); its stderr:\n{stderr}",
        browser.display()
    );
    std::fs::read_to_string(&out_path).unwrap()
}

/// The DOM after the page has loaded and drawn, as Chromium serialises it.
struct Dom(String);

impl Dom {
    fn load(browser: &Path, page: &Page, fragment: &str) -> Dom {
        let url = format!("{}{fragment}", page.url);
        Dom(run_browser(
            browser,
            page.dir.path(),
            &["--dump-dom".to_owned()],
            &url,
        ))
    }

    /// The value of attribute `name` of the `<body>` element.
    fn body_attr(&self, name: &str) -> Option<String> {
        let start = self.0.find("<body")?;
        let tag = &self.0[start..start + self.0[start..].find('>')?];
        let key = format!(" {name}=\"");
        let at = tag.find(&key)? + key.len();
        Some(tag[at..at + tag[at..].find('"')?].to_owned())
    }

    /// The opening tag and inner HTML of the element with id `id` (elements without nesting
    /// of the same tag name).
    fn element(&self, id: &str) -> (String, String) {
        let key = format!("id=\"{id}\"");
        let at = self
            .0
            .find(&key)
            .unwrap_or_else(|| panic!("no element #{id} in the DOM"));
        let open = self.0[..at].rfind('<').unwrap();
        let tag_name: String = self.0[open + 1..]
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric())
            .collect();
        let inner_start = at + self.0[at..].find('>').unwrap() + 1;
        let close = format!("</{tag_name}>");
        let inner_end = inner_start + self.0[inner_start..].find(&close).unwrap();
        (
            self.0[open..inner_start].to_owned(),
            self.0[inner_start..inner_end].to_owned(),
        )
    }

    fn text(&self, id: &str) -> String {
        self.element(id).1
    }

    fn hidden(&self, id: &str) -> bool {
        self.element(id).0.contains(" hidden")
    }

    /// Asserts the page drew a frame and reported no script error.
    fn assert_rendered_without_errors(&self, what: &str) {
        let errors = self.text("errors");
        assert_eq!(
            self.body_attr("data-errors").as_deref(),
            Some("0"),
            "{what}: the page reports script errors: {errors}"
        );
        assert!(errors.trim().is_empty(), "{what}: {errors}");
        assert_eq!(
            self.body_attr("data-rendered").as_deref(),
            Some("1"),
            "{what}: the page did not finish a frame"
        );
    }
}

fn q_text(q: Option<f64>) -> String {
    match q {
        Some(q) => format!("Q = {q:.4}"),
        None => "cannot hold".to_owned(),
    }
}

#[test]
fn the_page_loads_in_chromium_without_errors_and_shows_the_optimum() {
    let Some(browser) = browser_or_skip("the_page_loads_in_chromium") else {
        return;
    };
    let view = bulb_view();
    let page = write_page(&view);
    let dom = Dom::load(&browser, &page, "");
    dom.assert_rendered_without_errors("default view");
    assert_eq!(dom.body_attr("data-task").as_deref(), Some("1"));
    assert_eq!(dom.body_attr("data-grasp").as_deref(), Some("1"));
    let triangles: usize = dom.body_attr("data-triangles").unwrap().parse().unwrap();
    assert!(triangles > 1000, "only {triangles} triangles drawn");
    let optimum = &view.tasks[0].grasps[0];
    assert_eq!(dom.text("grasp-q"), q_text(optimum.q));
    assert_eq!(dom.text("grasp-placement"), optimum.placement);
    // The scene name is shown as text, markup characters and all.
    assert_eq!(dom.text("scene-name"), "bulb &lt;Example 1&gt; &amp; base");
    assert!(dom.hidden("no-grasp"));
    assert!(dom.hidden("link-notice"));
    // One button per grasp of the task, the optimum selected.
    let list = dom.text("grasp-list");
    assert_eq!(list.matches("<button").count(), 3);
    assert!(list.contains("aria-selected=\"true\""));
}

#[test]
fn the_address_selects_the_task_and_grasp() {
    let Some(browser) = browser_or_skip("the_address_selects_the_task_and_grasp") else {
        return;
    };
    let view = bulb_view();
    let page = write_page(&view);

    // By number: task 1, its second grasp.
    let dom = Dom::load(&browser, &page, "#task=1&grasp=2");
    dom.assert_rendered_without_errors("#task=1&grasp=2");
    assert_eq!(dom.body_attr("data-task").as_deref(), Some("1"));
    assert_eq!(dom.body_attr("data-grasp").as_deref(), Some("2"));
    let second = &view.tasks[0].grasps[1];
    assert_eq!(dom.text("grasp-q"), q_text(second.q));
    assert_eq!(dom.text("grasp-placement"), second.placement);

    // By name: task b, its third grasp, which cannot hold the task.
    let dom = Dom::load(&browser, &page, "#task=b&grasp=3");
    dom.assert_rendered_without_errors("#task=b&grasp=3");
    assert_eq!(dom.body_attr("data-task").as_deref(), Some("2"));
    assert_eq!(dom.body_attr("data-grasp").as_deref(), Some("3"));
    assert_eq!(view.tasks[1].grasps[2].q, None);
    assert_eq!(dom.text("grasp-q"), "cannot hold");

    // A task no grasp holds: a clear message, the object drawn alone.
    let dom = Dom::load(&browser, &page, "#task=3&grasp=1");
    dom.assert_rendered_without_errors("#task=3");
    assert_eq!(dom.body_attr("data-task").as_deref(), Some("3"));
    assert_eq!(dom.body_attr("data-grasp").as_deref(), Some("0"));
    assert!(!dom.hidden("no-grasp"));
    assert!(dom.text("no-grasp").starts_with("No grasp holds task “c”"));
    assert!(dom.hidden("grasp-info"));
    let triangles: usize = dom.body_attr("data-triangles").unwrap().parse().unwrap();
    assert!(triangles > 0);
}

#[test]
fn a_bad_address_is_explained_and_the_default_shown() {
    let Some(browser) = browser_or_skip("a_bad_address_is_explained") else {
        return;
    };
    let view = bulb_view();
    let page = write_page(&view);
    let dom = Dom::load(&browser, &page, "#task=9&grasp=2");
    dom.assert_rendered_without_errors("#task=9&grasp=2");
    assert!(!dom.hidden("link-notice"));
    assert!(dom.text("link-notice").contains("task “9”"));
    assert_eq!(dom.body_attr("data-task").as_deref(), Some("1"));
    assert_eq!(dom.body_attr("data-grasp").as_deref(), Some("2"));
}

#[test]
fn bad_view_data_is_reported_as_an_error_naming_the_field() {
    let Some(browser) = browser_or_skip("bad_view_data_is_reported") else {
        return;
    };
    let mut view = bulb_view();
    view.object[1].triangles[5] = [0, 1, 100_000];
    let page = write_page(&view);
    let dom = Dom::load(&browser, &page, "");
    let errors = dom.text("errors");
    assert_eq!(
        dom.body_attr("data-errors").as_deref(),
        Some("1"),
        "{errors}"
    );
    assert!(
        errors.contains("object[1].triangles[5] must be three vertex indices below"),
        "{errors}"
    );
    // The rest of the scene is still drawn.
    assert_eq!(dom.body_attr("data-rendered").as_deref(), Some("1"));
}

/// Drives every control once after load, as a user would: orbit, pan, pinch, wheel, the
/// keys, a toggle, a resize.
const DRIVER: &str = r#"<script>
window.addEventListener('load', function () {
  var c = document.getElementById('view');
  function pe(type, x, y, extra) {
    var init = { pointerId: 1, clientX: x, clientY: y, bubbles: true, cancelable: true,
      button: 0, buttons: 1 };
    for (var k in extra || {}) { init[k] = extra[k]; }
    c.dispatchEvent(new PointerEvent(type, init));
  }
  pe('pointerdown', 600, 400); pe('pointermove', 660, 430); pe('pointerup', 660, 430);
  pe('pointerdown', 600, 400, { shiftKey: true }); pe('pointermove', 630, 390);
  pe('pointerup', 630, 390);
  pe('pointerdown', 500, 400, { pointerId: 2 }); pe('pointerdown', 700, 400, { pointerId: 3 });
  pe('pointermove', 450, 400, { pointerId: 2 }); pe('pointerup', 450, 400, { pointerId: 2 });
  pe('pointerup', 700, 400, { pointerId: 3 });
  c.dispatchEvent(new WheelEvent('wheel', { deltaY: 240, bubbles: true, cancelable: true }));
  ['ArrowDown', 'ArrowRight', 'r', '+', '-', 'p', 'p'].forEach(function (key) {
    window.dispatchEvent(new KeyboardEvent('keydown', { key: key }));
  });
  document.getElementById('see-through').click();
  document.getElementById('reset-view').click();
  document.getElementById('panel-toggle').click();
  document.getElementById('panel-toggle').click();
  window.dispatchEvent(new Event('resize'));
  document.body.dataset.driven = '1';
});
</script>
</body>"#;

#[test]
fn the_controls_work_without_errors() {
    let Some(browser) = browser_or_skip("the_controls_work_without_errors") else {
        return;
    };
    let view = bulb_view();
    let html = view_html(&view);
    assert_eq!(html.matches("</body>").count(), 1);
    let page = write_page(&view);
    std::fs::write(
        page.dir.path().join("view.html"),
        html.replace("</body>", DRIVER),
    )
    .unwrap();
    let dom = Dom::load(&browser, &page, "");
    assert_eq!(dom.body_attr("data-driven").as_deref(), Some("1"));
    dom.assert_rendered_without_errors("after every control");
    let frames: usize = dom.body_attr("data-frames").unwrap().parse().unwrap();
    assert!(frames > 1, "no frame drawn after the first ({frames})");
    // ↓ went to task 2, → to its second grasp.
    assert_eq!(dom.body_attr("data-task").as_deref(), Some("2"));
    assert_eq!(dom.body_attr("data-grasp").as_deref(), Some("2"));
    assert_eq!(dom.text("grasp-q"), q_text(view.tasks[1].grasps[1].q));
}

// ------------------------------------------------------------------ the screenshot

/// An 8-bit RGB image.
struct Image {
    width: usize,
    height: usize,
    rgb: Vec<[u8; 3]>,
}

fn read_png(path: &Path) -> Image {
    let mut decoder = png::Decoder::new(BufReader::new(File::open(path).unwrap()));
    decoder.set_transformations(png::Transformations::normalize_to_color8());
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let channels = match info.color_type {
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        other => panic!("unexpected PNG colour type {other:?}"),
    };
    let (width, height) = (info.width as usize, info.height as usize);
    let mut rgb = Vec::with_capacity(width * height);
    for y in 0..height {
        let row = &buf[y * info.line_size..y * info.line_size + width * channels];
        rgb.extend(row.chunks(channels).map(|p| [p[0], p[1], p[2]]));
    }
    Image { width, height, rgb }
}

fn hex_rgb(hex: &str) -> [f64; 3] {
    let v = u32::from_str_radix(hex.trim_start_matches('#'), 16).unwrap();
    [(v >> 16) & 255, (v >> 8) & 255, v & 255].map(f64::from)
}

/// Whether `p` is `base` shaded (scaled by a Lambert factor in [0.3, 1]), up to rounding and
/// anti-aliasing.
fn is_shade_of(p: [u8; 3], base: [f64; 3]) -> bool {
    let p = p.map(f64::from);
    let k = (p[0] * base[0] + p[1] * base[1] + p[2] * base[2])
        / (base[0] * base[0] + base[1] * base[1] + base[2] * base[2]);
    (0.3..=1.02).contains(&k) && (0..3).all(|i| (p[i] - k * base[i]).abs() <= 4.0)
}

/// The page's screenshot at [`WINDOW`], written to `shot`.
fn screenshot(browser: &Path, page: &Page, shot: &Path) -> Image {
    run_browser(
        browser,
        page.dir.path(),
        &[
            format!("--screenshot={}", shot.display()),
            format!("--window-size={},{}", WINDOW.0, WINDOW.1),
        ],
        &page.url,
    );
    read_png(shot)
}

/// `view` with every length multiplied by `s`, in unit `unit`.
fn scaled(view: &ViewData, s: f64, unit: &str) -> ViewData {
    let mesh = |m: &MeshView| MeshView {
        name: m.name.clone(),
        vertices: m.vertices.iter().map(|&p| scale(p, s)).collect(),
        triangles: m.triangles.clone(),
    };
    let mut out = view.clone();
    out.length_unit = unit.to_owned();
    out.object = view.object.iter().map(mesh).collect();
    out.center = scale(view.center, s);
    out.radius = view.radius * s;
    for grasp in out.tasks.iter_mut().flat_map(|t| &mut t.grasps) {
        let hand = &mut grasp.hand;
        hand.palm = mesh(&hand.palm);
        hand.axle = hand.axle.map(|p| scale(p, s));
        for chain in &mut hand.links {
            for p in chain.iter_mut() {
                *p = scale(*p, s);
            }
        }
        hand.link_radius *= s;
        hand.tips = hand.tips.iter().map(mesh).collect();
        for c in &mut grasp.contacts {
            c.position = scale(c.position, s);
            c.arrow_length *= s;
        }
    }
    out
}

#[test]
fn the_picture_does_not_depend_on_the_length_unit() {
    let Some(browser) = browser_or_skip("the_picture_does_not_depend_on_the_length_unit") else {
        return;
    };
    let in_mm = bulb_view();
    let in_m = scaled(&in_mm, 1e-3, "m");
    let (page_mm, page_m) = (write_page(&in_mm), write_page(&in_m));
    let a = screenshot(&browser, &page_mm, &page_mm.dir.path().join("mm.png"));
    let b = screenshot(&browser, &page_m, &page_m.dir.path().join("m.png"));
    // The scene, right of the panel (whose text names the unit).
    let mut differing = 0usize;
    let mut total = 0usize;
    for y in 0..a.height {
        for x in 320..a.width {
            let (p, q) = (a.rgb[y * a.width + x], b.rgb[y * a.width + x]);
            total += 1;
            if (0..3).any(|i| p[i].abs_diff(q[i]) > 8) {
                differing += 1;
            }
        }
    }
    // Not two blank pictures: the scene covers a good part of the picture in metres.
    let background = b.rgb[0];
    let drawn = b.rgb.iter().filter(|&&p| p != background).count();
    assert!(drawn * 10 > b.rgb.len(), "the picture in m is nearly blank");
    let share = differing as f64 / total as f64;
    eprintln!("mm and m: {differing} of {total} scene pixels differ");
    assert!(
        share < 0.002,
        "{:.2}% of the scene's pixels differ between mm and m",
        100.0 * share
    );
}

#[test]
fn the_screenshot_shows_the_scene() {
    let Some(browser) = browser_or_skip("the_screenshot_shows_the_scene") else {
        return;
    };
    let view = bulb_view();
    let page = write_page(&view);
    let part_colors = Dom::load(&browser, &page, "")
        .body_attr("data-part-colors")
        .unwrap();
    // Kept after the test, for a look: target/tmp/html_view.png and .html.
    let kept = Path::new(env!("CARGO_TARGET_TMPDIR"));
    std::fs::write(kept.join("html_view.html"), view_html(&view)).unwrap();
    let shot = kept.join("html_view.png");
    let image = screenshot(&browser, &page, &shot);
    assert_eq!(
        (image.width, image.height),
        (WINDOW.0 as usize, WINDOW.1 as usize)
    );

    let mut counts: HashMap<[u8; 3], usize> = HashMap::new();
    for &p in &image.rgb {
        *counts.entry(p).or_default() += 1;
    }
    let (&background, _) = counts.iter().max_by_key(|(_, &n)| n).unwrap();
    assert!(
        counts.len() > 300,
        "only {} distinct colours: the picture is flat",
        counts.len()
    );
    let drawn = image.rgb.iter().filter(|&&p| p != background).count();
    let share = drawn as f64 / image.rgb.len() as f64;
    assert!(share > 0.15, "only {:.1}% of pixels drawn", 100.0 * share);

    // The middle of the image shows the object's parts, shaded.
    let parts: Vec<[f64; 3]> = part_colors.split(',').map(hex_rgb).collect();
    assert_eq!(parts.len(), view.object.len());
    let (x0, x1) = (image.width / 3, 2 * image.width / 3);
    let (y0, y1) = (image.height / 3, 2 * image.height / 3);
    let mut per_part = vec![0usize; parts.len()];
    let mut total = 0usize;
    for y in y0..y1 {
        for x in x0..x1 {
            let p = image.rgb[y * image.width + x];
            total += 1;
            if let Some(i) = parts.iter().position(|&b| is_shade_of(p, b)) {
                per_part[i] += 1;
            }
        }
    }
    let object_share = per_part.iter().sum::<usize>() as f64 / total as f64;
    assert!(
        object_share > 0.2,
        "only {:.1}% of the centre shows the object ({per_part:?})",
        100.0 * object_share
    );
    eprintln!(
        "screenshot: {} colours, {:.1}% drawn, centre {:.1}% object {per_part:?}",
        counts.len(),
        100.0 * share,
        100.0 * object_share
    );
    for (i, &n) in per_part.iter().enumerate() {
        assert!(
            n > 500,
            "part {} shows in only {n} centre pixels",
            view.object[i].name
        );
    }
}

/// Reads the canvas after the first frame: of the pixels within 0.9 of the palm disc's
/// smallest projected radius (`data-palm-disc`), how many are opaque and a shade of the
/// object's first part (the test `is_shade_of`). Written to `data-disc-check` as
/// "shaded,seen,x y;x y;..." (the first few shaded pixels, CSS pixels). In the page itself,
/// so that the disc's position and the pixels come from the same window.
const DISC_CHECK: &str = r#"<script>
(function () {
  function check() {
    var b = document.body.dataset;
    if (b.rendered !== '1' || !b.palmDisc) { setTimeout(check, 20); return; }
    var d = b.palmDisc.split(',').map(Number);
    var hex = b.partColors.split(',')[0];
    var base = [1, 3, 5].map(function (i) { return parseInt(hex.substr(i, 2), 16); });
    var bb = base[0] * base[0] + base[1] * base[1] + base[2] * base[2];
    var canvas = document.getElementById('view');
    var dpr = window.devicePixelRatio || 1;
    var r = 0.9 * d[2];
    var x0 = Math.floor((d[0] - r) * dpr), y0 = Math.floor((d[1] - r) * dpr);
    var w = Math.ceil(2 * r * dpr) + 1, h = w;
    var px = canvas.getContext('2d').getImageData(x0, y0, w, h).data;
    var shaded = 0, seen = 0, where = [];
    for (var y = 0; y < h; y += 1) {
      for (var x = 0; x < w; x += 1) {
        var cx = (x0 + x + 0.5) / dpr, cy = (y0 + y + 0.5) / dpr;
        if (Math.hypot(cx - d[0], cy - d[1]) > r) { continue; }
        var o = 4 * (y * w + x);
        seen += 1;
        var p = [px[o], px[o + 1], px[o + 2]];
        var k = (p[0] * base[0] + p[1] * base[1] + p[2] * base[2]) / bb;
        var shade = px[o + 3] > 250 && k >= 0.3 && k <= 1.02 &&
          [0, 1, 2].every(function (i) { return Math.abs(p[i] - k * base[i]) <= 4; });
        if (shade) {
          shaded += 1;
          if (where.length < 5) { where.push(cx.toFixed(0) + ' ' + cy.toFixed(0)); }
        }
      }
    }
    b.discCheck = shaded + ',' + seen + ',' + where.join(';');
  }
  window.addEventListener('load', check);
})();
</script>
</body>"#;

/// The bulb's own view data (from its plan), as the view opens: no pixel of the palm disc
/// shows sphere S (sorting by depth alone drew S's faces through the disc, in spokes about
/// the palm contact).
#[test]
fn the_palm_disc_hides_the_object_behind_it() {
    let Some(browser) = browser_or_skip("the_palm_disc_hides_the_object_behind_it") else {
        return;
    };
    use grasplan::files::scene::{load_scene, SceneOverrides};
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let scene = load_scene(&examples.join("bulb.toml"), &SceneOverrides::default()).unwrap();
    let result = grasplan::plan::Planner::default()
        .plan(&scene.problem)
        .map(|p| p.result)
        .unwrap();
    let report = grasplan::plan::report::Report::new(&scene.problem, Some(&scene.path), &result);
    let data = grasplan_figures::model::PlanData::new(&scene.problem, &report).unwrap();
    let view = grasplan_figures::model::view_data(&data, 1).unwrap();
    let page = write_page(&view);
    let html = view_html(&view);
    assert_eq!(html.matches("</body>").count(), 1);
    std::fs::write(
        page.dir.path().join("view.html"),
        html.replace("</body>", DISC_CHECK),
    )
    .unwrap();
    let dom = Dom::load(&browser, &page, "");
    dom.assert_rendered_without_errors("the bulb's view");
    let reach: f64 = dom
        .body_attr("data-palm-disc")
        .expect("the palm disc splits the drawing")
        .split(',')
        .nth(2)
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        reach > 15.0,
        "the disc is only {reach} px across its short axis"
    );
    let check = dom
        .body_attr("data-disc-check")
        .expect("the disc was checked");
    let mut fields = check.splitn(3, ',');
    let shaded: usize = fields.next().unwrap().parse().unwrap();
    let seen: usize = fields.next().unwrap().parse().unwrap();
    assert!(seen > 500, "only {seen} disc pixels read");
    assert_eq!(
        shaded,
        0,
        "{shaded} of {seen} disc pixels show sphere S, at {}",
        fields.next().unwrap_or("")
    );
}
