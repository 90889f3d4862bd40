//! Pictures of a grasp (as the paper's Figs. 4 and 5): the object's parts as shaded surfaces,
//! the hand at its pose, the contacts with their inward normals and friction cones, a legend
//! and the object frame's axes at its origin; orthographic, painter's algorithm, Lambert
//! shading.
//!
//! Visibility: triangles, links and fingertips are sorted far to near, on either side of the
//! palm disc's plane: what lies beyond the plane (seen from the camera) is drawn first, then
//! the disc, then what lies on the camera's side, triangles and links crossing the plane cut
//! in two (exact for the disc, which touches the object at the palm contact). A contact whose
//! outward normal faces the viewer is drawn on top of everything (so the fingertip pressing on
//! it does not hide it); one facing away is sorted with the rest, and the object hides it.

use crate::camera::Camera;
use crate::canvas::{Anchor, Canvas, Fill, Rgb, Shape, Stroke};
use crate::view::{ContactView, GraspView, MeshView, ViewData};
use nalgebra::Vector3;

/// Picture size \[px\].
pub const WIDTH: u32 = 800;
/// Picture size \[px\].
pub const HEIGHT: u32 = 640;
/// Height of the legend band at the top \[px\].
const LEGEND_HEIGHT: f64 = 78.0;
/// Margin around the drawing \[px\].
const MARGIN: f64 = 24.0;

/// A viewpoint relative to the grasp: azimuth measured from the side the hand comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Viewpoint {
    /// Its name, in file names.
    pub name: &'static str,
    /// Azimuth about the object's +z, added to the azimuth of the hand's side \[rad\].
    pub azimuth_offset: f64,
    /// Elevation above the object's xy plane \[rad\].
    pub elevation: f64,
}

/// The three viewpoints of every grasp: from the side of the approach, at three quarters from
/// above, and from behind the object.
pub const VIEWPOINTS: [Viewpoint; 3] = [
    Viewpoint {
        name: "side",
        azimuth_offset: std::f64::consts::FRAC_PI_2,
        elevation: 0.17453292519943295, // 10°
    },
    Viewpoint {
        name: "oblique",
        azimuth_offset: std::f64::consts::FRAC_PI_4,
        elevation: 0.6108652381980153, // 35°
    },
    Viewpoint {
        name: "back",
        azimuth_offset: 2.792526803190927, // 160°
        elevation: 0.3490658503988659,     // 20°
    },
];

/// Soft colours of the object's parts, in part order (cycled).
pub const PART_COLORS: [Rgb; 5] = [
    Rgb(135, 170, 215),
    Rgb(232, 175, 120),
    Rgb(150, 200, 150),
    Rgb(210, 155, 195),
    Rgb(205, 200, 125),
];
/// The hand's colour.
pub const HAND_COLOR: Rgb = Rgb(150, 150, 156);
/// The fill of a contact dot.
pub const CONTACT_COLOR: Rgb = Rgb(210, 25, 25);
/// The colour of the object frame's origin marker.
pub const ORIGIN_COLOR: Rgb = Rgb(0, 0, 0);
const NORMAL_COLOR: Rgb = Rgb(140, 15, 15);
const CONE_COLOR: Rgb = Rgb(245, 150, 40);
const TEXT: Rgb = Rgb(25, 25, 25);
/// Radius of a contact dot \[px\].
pub const CONTACT_DOT_RADIUS: f64 = 4.5;

/// The camera of viewpoint `vp` on `grasp` (or the object alone), framing the object and the
/// hand in the picture.
pub fn grasp_camera(view: &ViewData, grasp: Option<&GraspView>, vp: &Viewpoint) -> Camera {
    // The azimuth of the side the hand is on (from the palm point back to the hand origin).
    let base = grasp
        .map(|g| {
            let d = Vector3::from(g.hand.axle[0]) - Vector3::from(g.hand.axle[1]);
            if d.x.hypot(d.y) > 1e-9 * d.norm().max(1e-300) {
                d.y.atan2(d.x)
            } else {
                0.0
            }
        })
        .unwrap_or(0.0);
    let mut pts: Vec<[f64; 3]> = view
        .object
        .iter()
        .flat_map(|m| m.vertices.iter().copied())
        .collect();
    if let Some(g) = grasp {
        pts.extend(g.hand.palm.vertices.iter().copied());
        pts.extend(g.hand.axle.iter().copied());
        pts.extend(g.hand.links.iter().flatten().copied());
        pts.extend(g.hand.tips.iter().flat_map(|m| m.vertices.iter().copied()));
        pts.extend(
            g.hand
                .bodies
                .iter()
                .flat_map(|m| m.vertices.iter().copied()),
        );
        for c in &g.contacts {
            let p = Vector3::from(c.position) - Vector3::from(c.normal) * c.arrow_length;
            pts.push(p.into());
        }
    }
    Camera::from_angles(base + vp.azimuth_offset, vp.elevation).fit(
        &pts,
        MARGIN,
        LEGEND_HEIGHT + MARGIN,
        WIDTH as f64 - 2.0 * MARGIN,
        HEIGHT as f64 - LEGEND_HEIGHT - 2.0 * MARGIN - 24.0,
    )
}

struct Painter {
    /// (layer, depth, shape): drawn by layer, then far to near.
    items: Vec<(u8, f64, Shape)>,
    light: Vector3<f64>,
    /// Triangles deeper than this (extent along the view direction, length unit) are
    /// bisected along their longest edge, so that sorting by centroid depth stays right.
    max_depth_extent: f64,
    /// The palm disc's plane, when the picture has a hand seen not edge-on to it.
    plane: Option<Plane>,
}

/// The plane of the palm disc, the one splitting plane of the pictures' painter: what lies
/// beyond it (seen from the camera) is drawn before the disc ([`FAR_LAYER`]), what lies on
/// the camera's side after it ([`NEAR_LAYER`]), with triangles and links crossing it cut in
/// two. The disc touches the object at the palm contact, where sorting by centroid depth
/// alone puts object facets in front of it.
#[derive(Debug, Clone, Copy)]
struct Plane {
    /// A point of the plane.
    point: Vector3<f64>,
    /// Unit normal, towards the camera.
    normal: Vector3<f64>,
    /// Points within this distance of the plane are on it (length unit; the view data's
    /// vertices are rounded to 6 significant digits).
    tolerance: f64,
}

impl Plane {
    /// Signed distance of `x` from the plane, positive on the camera's side.
    fn side(&self, x: &Vector3<f64>) -> f64 {
        self.normal.dot(&(x - self.point))
    }

    /// The layer of what lies at signed distance `s`. What lies on the plane (a face the
    /// disc rests on) is drawn before the disc.
    fn layer(&self, s: f64) -> u8 {
        if s > self.tolerance {
            NEAR_LAYER
        } else {
            FAR_LAYER
        }
    }
}

/// Layers of the painter: beyond the palm disc's plane, the disc, on the camera's side (and
/// everything when there is no disc to split by).
const FAR_LAYER: u8 = 0;
const DISC_LAYER: u8 = 1;
const NEAR_LAYER: u8 = 2;

/// Cuts triangle `t` by `plane` into the pieces on either side, with their layers.
fn split_by_plane(t: [Vector3<f64>; 3], plane: &Plane, out: &mut Vec<(u8, [Vector3<f64>; 3])>) {
    let s = t.map(|v| plane.side(&v));
    let tol = plane.tolerance;
    // A triangle in the plane (a face the disc rests on) is drawn before the disc.
    if s.iter().all(|&d| d <= tol) {
        return out.push((FAR_LAYER, t));
    }
    if s.iter().all(|&d| d >= -tol) {
        return out.push((NEAR_LAYER, t));
    }
    // One corner alone on its side (strictly), the other two on the other side or on the
    // plane: a triangle on the lone corner's side and a quadrilateral on the other.
    let lone = (0..3)
        .find(|&i| {
            let (j, k) = ((i + 1) % 3, (i + 2) % 3);
            (s[i] > tol && s[j] <= tol && s[k] <= tol)
                || (s[i] < -tol && s[j] >= -tol && s[k] >= -tol)
        })
        .unwrap_or(0);
    let (i, j, k) = (lone, (lone + 1) % 3, (lone + 2) % 3);
    let cut = |a: usize, b: usize| {
        let (sa, sb) = (s[a], s[b]);
        let u = if (sa - sb).abs() > 0.0 {
            sa / (sa - sb)
        } else {
            0.5
        };
        t[a] + (t[b] - t[a]) * u.clamp(0.0, 1.0)
    };
    let (pj, pk) = (cut(i, j), cut(i, k));
    let (lone_layer, rest_layer) = if s[i] > 0.0 {
        (NEAR_LAYER, FAR_LAYER)
    } else {
        (FAR_LAYER, NEAR_LAYER)
    };
    out.push((lone_layer, [t[i], pj, pk]));
    out.push((rest_layer, [pj, t[j], t[k]]));
    out.push((rest_layer, [pj, t[k], pk]));
}

/// Splits triangle `t` along its longest edge until its extent along `toward` is at most
/// `max_extent` (at most 4 levels).
fn bisect(
    t: [Vector3<f64>; 3],
    toward: &Vector3<f64>,
    max_extent: f64,
    level: u32,
    out: &mut Vec<[Vector3<f64>; 3]>,
) {
    let d = t.map(|v| v.dot(toward));
    let extent = d[0].max(d[1]).max(d[2]) - d[0].min(d[1]).min(d[2]);
    if extent <= max_extent || level >= 4 {
        out.push(t);
        return;
    }
    let e = [
        (t[1] - t[0]).norm(),
        (t[2] - t[1]).norm(),
        (t[0] - t[2]).norm(),
    ];
    let k = (0..3).max_by(|&a, &b| e[a].total_cmp(&e[b])).unwrap_or(0);
    let (a, b, c) = (t[k], t[(k + 1) % 3], t[(k + 2) % 3]);
    let m = 0.5 * (a + b);
    bisect([a, m, c], toward, max_extent, level + 1, out);
    bisect([m, b, c], toward, max_extent, level + 1, out);
}

impl Painter {
    /// The front faces of a closed mesh (`two_sided`: every face, lit on the camera's side),
    /// cut by the palm disc's plane.
    fn mesh(&mut self, cam: &Camera, mesh: &MeshView, color: Rgb, two_sided: bool) {
        self.faces(cam, mesh, color, two_sided, None, None);
    }

    /// A mesh drawn see-through (a hand's links and palm: the object and the contacts stay
    /// visible behind them).
    fn translucent(&mut self, cam: &Camera, mesh: &MeshView, color: Rgb, opacity: f64) {
        self.faces(cam, mesh, color, false, None, Some(opacity));
    }

    /// The palm disc: flat, so its triangles need neither bisecting nor cutting.
    fn disc(&mut self, cam: &Camera, mesh: &MeshView, color: Rgb) {
        let layer = if self.plane.is_some() {
            DISC_LAYER
        } else {
            FAR_LAYER
        };
        self.faces(cam, mesh, color, true, Some(layer), None);
    }

    /// The faces of `mesh`, in `layer` or (`None`) cut by the plane and bisected.
    fn faces(
        &mut self,
        cam: &Camera,
        mesh: &MeshView,
        color: Rgb,
        two_sided: bool,
        layer: Option<u8>,
        opacity: Option<f64>,
    ) {
        let mut sides = Vec::new();
        let mut pieces = Vec::new();
        for t in &mesh.triangles {
            let [a, b, c] = t.map(|i| Vector3::from(mesh.vertices[i as usize]));
            let mut n = (b - a).cross(&(c - a));
            let len = n.norm();
            if len == 0.0 {
                continue;
            }
            n /= len;
            if n.dot(&cam.toward) <= 0.0 {
                if !two_sided {
                    continue;
                }
                n = -n;
            }
            let shade = 0.38 + 0.62 * n.dot(&self.light).max(0.0);
            let col = color.scaled(shade);
            sides.clear();
            match (layer, &self.plane) {
                (Some(l), _) => sides.push((l, [a, b, c])),
                (None, Some(plane)) => split_by_plane([a, b, c], plane, &mut sides),
                (None, None) => sides.push((FAR_LAYER, [a, b, c])),
            }
            for &(l, t) in &sides {
                pieces.clear();
                if layer.is_some() {
                    pieces.push(t);
                } else {
                    bisect(t, &cam.toward, self.max_depth_extent, 0, &mut pieces);
                }
                for piece in &pieces {
                    let [pa, pb, pc] = piece.map(|v| cam.project(&v.into()));
                    let points = [[pa[0], pa[1]], [pb[0], pb[1]], [pc[0], pc[1]]];
                    let shape = match opacity {
                        None => Shape::Facet { points, color: col },
                        Some(opacity) => Shape::Polygon {
                            points: points.to_vec(),
                            fill: Some(Fill {
                                color: col,
                                opacity,
                            }),
                            stroke: None,
                        },
                    };
                    self.items.push((l, (pa[2] + pb[2] + pc[2]) / 3.0, shape));
                }
            }
        }
    }

    /// The layer of what is drawn about point `x`.
    fn layer_at(&self, x: &Vector3<f64>) -> u8 {
        self.plane.map_or(FAR_LAYER, |p| p.layer(p.side(x)))
    }

    /// A thick segment, cut in pieces so that depth sorting stays right along it.
    /// A rod crossing the palm disc's plane is cut where it crosses.
    fn rod(&mut self, cam: &Camera, a: &[f64; 3], b: &[f64; 3], width: f64, color: Rgb) {
        const PIECES: usize = 4;
        let (pa, pb) = (cam.project(a), cam.project(b));
        let (va, vb) = (Vector3::from(*a), Vector3::from(*b));
        let mut cuts: Vec<f64> = (0..=PIECES).map(|k| k as f64 / PIECES as f64).collect();
        if let Some(plane) = &self.plane {
            let (sa, sb) = (plane.side(&va), plane.side(&vb));
            if (sa < -plane.tolerance && sb > plane.tolerance)
                || (sa > plane.tolerance && sb < -plane.tolerance)
            {
                let u = sa / (sa - sb);
                let at = cuts.partition_point(|&c| c < u);
                cuts.insert(at, u);
            }
        }
        for w in cuts.windows(2) {
            let (s, e) = (w[0], w[1]);
            let at = |u: f64| [0, 1, 2].map(|i| pa[i] + (pb[i] - pa[i]) * u);
            let (p, q) = (at(s), at(e));
            let layer = self.layer_at(&(va + (vb - va) * (0.5 * (s + e))));
            self.items.push((
                layer,
                0.5 * (p[2] + q[2]),
                Shape::Polyline {
                    points: vec![[p[0], p[1]], [q[0], q[1]]],
                    stroke: Stroke::solid(color, width),
                },
            ));
        }
    }
}

/// The plane of the palm disc `palm` (a fan about its first vertex), its normal towards the
/// camera; `None` for a palm that is not flat, a degenerate one, or one seen edge-on.
/// The opacity of a hand's links and palm in the grasp pictures.
const BODY_OPACITY: f64 = 0.45;

fn disc_plane(palm: &MeshView, cam: &Camera, radius: f64) -> Option<Plane> {
    let [a, b, c] = palm
        .triangles
        .first()?
        .map(|i| palm.vertices.get(i as usize).copied().map(Vector3::from));
    let (a, b, c) = (a?, b?, c?);
    let n = (b - a).cross(&(c - a));
    let len = n.norm();
    if len.is_nan() || len <= 0.0 {
        return None;
    }
    let mut n = n / len;
    let tolerance = 1e-4 * radius.max(1e-300);
    // Only a flat palm (the disc of the view data) splits the picture.
    if palm
        .vertices
        .iter()
        .any(|v| n.dot(&(Vector3::from(*v) - a)).abs() > tolerance)
    {
        return None;
    }
    let facing = n.dot(&cam.toward);
    if facing.abs() < 1e-9 {
        return None;
    }
    // `toward` points from the object to the camera.
    if facing < 0.0 {
        n = -n;
    }
    Some(Plane {
        point: a,
        normal: n,
        tolerance,
    })
}

/// Convex hull of 2-D points (monotone chain), counter-clockwise.
fn hull_2d(mut pts: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: &[f64; 2], a: &[f64; 2], b: &[f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut lower: Vec<[f64; 2]> = Vec::new();
    for p in &pts {
        while lower.len() >= 2 && cross(&lower[lower.len() - 2], &lower[lower.len() - 1], p) <= 0.0
        {
            lower.pop();
        }
        lower.push(*p);
    }
    let mut upper: Vec<[f64; 2]> = Vec::new();
    for p in pts.iter().rev() {
        while upper.len() >= 2 && cross(&upper[upper.len() - 2], &upper[upper.len() - 1], p) <= 0.0
        {
            upper.pop();
        }
        upper.push(*p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

/// The shapes of one contact: friction cone (apex at the contact, opening outwards, half-angle
/// atan μ), inward normal arrow (ending at the contact), and the dot, with their depth.
fn contact_shapes(cam: &Camera, c: &ContactView) -> Vec<(f64, Shape)> {
    let p = Vector3::from(c.position);
    let n = Vector3::from(c.normal);
    let out = -n;
    let len = c.arrow_length;
    let pp = cam.project(&c.position);
    let mut shapes = Vec::new();
    if c.cone_half_angle > 0.0 {
        let u = if out.x.abs() < 0.9 {
            out.cross(&Vector3::x()).normalize()
        } else {
            out.cross(&Vector3::y()).normalize()
        };
        let v = out.cross(&u);
        let r = len * c.cone_half_angle.tan();
        let base = p + out * len;
        let mut pts = vec![[pp[0], pp[1]]];
        let mut rim = Vec::new();
        for k in 0..32 {
            let a = std::f64::consts::TAU * k as f64 / 32.0;
            let q = cam.project(&(base + (u * a.cos() + v * a.sin()) * r).into());
            pts.push([q[0], q[1]]);
            rim.push([q[0], q[1]]);
        }
        rim.push(rim[0]);
        let depth = cam.project(&(p + out * (0.5 * len)).into())[2];
        shapes.push((
            depth,
            Shape::Polygon {
                points: hull_2d(pts),
                fill: Some(Fill {
                    color: CONE_COLOR,
                    opacity: 0.32,
                }),
                stroke: Some(Stroke {
                    color: CONE_COLOR.scaled(0.8),
                    width: 1.0,
                    opacity: 0.9,
                    dash: None,
                }),
            },
        ));
        shapes.push((
            depth,
            Shape::Polyline {
                points: rim,
                stroke: Stroke {
                    color: CONE_COLOR.scaled(0.8),
                    width: 0.8,
                    opacity: 0.9,
                    dash: None,
                },
            },
        ));
    }
    // The inward normal: from outside the object to the contact.
    let tail = cam.project(&(p + out * len).into());
    let (dx, dy) = (pp[0] - tail[0], pp[1] - tail[1]);
    let l = dx.hypot(dy);
    let depth = cam.project(&(p + out * (0.5 * len)).into())[2];
    if l > 1.0 {
        let (ux, uy) = (dx / l, dy / l);
        let head = 9.0f64.min(0.5 * l);
        let back = [
            pp[0] - ux * (head + CONTACT_DOT_RADIUS),
            pp[1] - uy * (head + CONTACT_DOT_RADIUS),
        ];
        let tip = [
            pp[0] - ux * CONTACT_DOT_RADIUS,
            pp[1] - uy * CONTACT_DOT_RADIUS,
        ];
        shapes.push((
            depth,
            Shape::Polyline {
                points: vec![[tail[0], tail[1]], back],
                stroke: Stroke::solid(NORMAL_COLOR, 2.0),
            },
        ));
        shapes.push((
            depth,
            Shape::Polygon {
                points: vec![
                    tip,
                    [back[0] - uy * 0.45 * head, back[1] + ux * 0.45 * head],
                    [back[0] + uy * 0.45 * head, back[1] - ux * 0.45 * head],
                ],
                fill: Some(Fill::solid(NORMAL_COLOR)),
                stroke: None,
            },
        ));
    }
    shapes.push((
        pp[2],
        Shape::Circle {
            center: [pp[0], pp[1]],
            radius: CONTACT_DOT_RADIUS,
            fill: Some(Fill::solid(CONTACT_COLOR)),
            stroke: Some(Stroke::solid(Rgb(255, 255, 255), 1.2)),
        },
    ));
    shapes
}

/// A picture of `grasp` (or of the object alone) from `camera`, with `legend` lines at the
/// top.
pub fn draw_grasp(
    view: &ViewData,
    grasp: Option<&GraspView>,
    camera: &Camera,
    legend: &[String],
) -> Canvas {
    let cam = camera;
    let light = (cam.right * -0.35 + cam.up * 0.6 + cam.toward).normalize();
    let mut painter = Painter {
        items: Vec::new(),
        light,
        max_depth_extent: 0.06 * view.radius,
        plane: grasp.and_then(|g| disc_plane(&g.hand.palm, cam, view.radius)),
    };
    for (i, m) in view.object.iter().enumerate() {
        painter.mesh(cam, m, PART_COLORS[i % PART_COLORS.len()], false);
    }
    let mut overlay: Vec<Shape> = Vec::new();
    let mut dots: Vec<Shape> = Vec::new();
    if let Some(g) = grasp {
        let h = &g.hand;
        let rod_width = (2.0 * h.link_radius * cam.scale).max(2.0);
        painter.disc(cam, &h.palm, HAND_COLOR.scaled(1.1));
        painter.rod(
            cam,
            &h.axle[0],
            &h.axle[1],
            rod_width * 1.6,
            HAND_COLOR.scaled(0.8),
        );
        for line in &h.links {
            if let Some(first) = line.first() {
                painter.rod(cam, &h.axle[0], first, rod_width, HAND_COLOR.scaled(0.8));
            }
            for w in line.windows(2) {
                painter.rod(cam, &w[0], &w[1], rod_width, HAND_COLOR.scaled(0.9));
            }
        }
        for tip in &h.tips {
            painter.mesh(cam, tip, HAND_COLOR, false);
        }
        for body in &h.bodies {
            painter.translucent(cam, body, HAND_COLOR.scaled(0.95), BODY_OPACITY);
        }
        for c in &g.contacts {
            let facing = (-Vector3::from(c.normal)).dot(&cam.toward) > 0.0;
            let mut shapes = contact_shapes(cam, c);
            if facing {
                let dot = shapes.pop().map(|(_, s)| s);
                overlay.extend(shapes.into_iter().map(|(_, s)| s));
                dots.extend(dot);
            } else {
                // Drawn about the middle of the normal arrow, outside the object.
                let mid =
                    Vector3::from(c.position) - Vector3::from(c.normal) * (0.5 * c.arrow_length);
                let layer = painter.layer_at(&mid);
                painter
                    .items
                    .extend(shapes.into_iter().map(|(d, s)| (layer, d, s)));
            }
        }
    }
    let mut items = painter.items;
    items.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut canvas = Canvas::new(WIDTH, HEIGHT);
    canvas.shapes.extend(items.into_iter().map(|(_, _, s)| s));
    canvas.shapes.extend(overlay);
    canvas.shapes.extend(dots);
    draw_axes(&mut canvas, cam, view.radius.max(1e-12) * 0.22);
    // Legend.
    canvas.rect(
        0.0,
        0.0,
        WIDTH as f64,
        LEGEND_HEIGHT,
        Some(Fill::solid(Rgb(247, 247, 247))),
        None,
    );
    for (i, line) in legend.iter().enumerate() {
        let size = if i == 0 { 17.0 } else { 14.0 };
        canvas.text(
            [14.0, 24.0 + 21.0 * i as f64],
            line.clone(),
            size,
            TEXT,
            Anchor::Start,
        );
    }
    // Key: the parts' colours, the hand, contacts.
    let mut x = 14.0;
    let y = HEIGHT as f64 - 14.0;
    let mut key = |canvas: &mut Canvas, color: Rgb, label: &str, dot: bool| {
        if dot {
            canvas.push(Shape::Circle {
                center: [x + 6.0, y - 5.0],
                radius: CONTACT_DOT_RADIUS,
                fill: Some(Fill::solid(color)),
                stroke: None,
            });
        } else {
            canvas.rect(x, y - 11.0, 12.0, 12.0, Some(Fill::solid(color)), None);
        }
        canvas.text([x + 17.0, y], label, 12.0, TEXT, Anchor::Start);
        x += 30.0 + crate::canvas::text_width(label, 12.0);
    };
    // A decomposed mesh's parts (`NAME#i`) share one key entry, with their count.
    let mut entries: Vec<(usize, String, usize)> = Vec::new();
    for (i, m) in view.object.iter().enumerate() {
        match m.name.rsplit_once('#') {
            Some((mesh, k)) if k.parse::<usize>().is_ok() => {
                match entries
                    .iter_mut()
                    .find(|(_, name, n)| *n > 0 && name == mesh)
                {
                    Some(e) => e.2 += 1,
                    None => entries.push((i, mesh.to_string(), 1)),
                }
            }
            _ => entries.push((i, m.name.clone(), 0)),
        }
    }
    for (i, name, parts) in entries {
        let label = if parts > 0 {
            format!("{name} ({parts} convex parts)")
        } else {
            name
        };
        key(
            &mut canvas,
            PART_COLORS[i % PART_COLORS.len()],
            &label,
            false,
        );
    }
    if grasp.is_some() {
        key(&mut canvas, HAND_COLOR, "hand", false);
        key(
            &mut canvas,
            CONTACT_COLOR,
            "contact, inward normal, friction cone",
            true,
        );
    }
    key(&mut canvas, ORIGIN_COLOR, "origin of F_O (x, y, z)", true);
    canvas
}

/// The object frame's axes at its origin (x red, y green, z blue), with a dot at the origin.
fn draw_axes(canvas: &mut Canvas, cam: &Camera, length: f64) {
    let o = cam.project(&[0.0, 0.0, 0.0]);
    let axes = [
        (Vector3::x(), Rgb(200, 40, 40), "x"),
        (Vector3::y(), Rgb(40, 150, 40), "y"),
        (Vector3::z(), Rgb(40, 70, 200), "z"),
    ];
    for (e, color, label) in axes {
        let d = cam.project_direction(&e);
        let (ex, ey) = (
            o[0] + d[0] * length * cam.scale,
            o[1] + d[1] * length * cam.scale,
        );
        if (ex - o[0]).hypot(ey - o[1]) < 4.0 {
            continue;
        }
        canvas.line([o[0], o[1]], [ex, ey], Stroke::solid(color, 2.0));
        canvas.text([ex + 3.0, ey + 4.0], label, 12.0, color, Anchor::Start);
    }
    canvas.push(Shape::Circle {
        center: [o[0], o[1]],
        radius: 3.5,
        fill: Some(Fill::solid(ORIGIN_COLOR)),
        stroke: Some(Stroke::solid(Rgb(255, 255, 255), 1.0)),
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_triangle_cut_by_the_plane_keeps_its_area_with_each_piece_on_its_side() {
        let plane = Plane {
            point: Vector3::new(0.0, 0.0, 0.3),
            normal: Vector3::z(),
            tolerance: 1e-12,
        };
        let area = |t: &[Vector3<f64>; 3]| 0.5 * (t[1] - t[0]).cross(&(t[2] - t[0])).norm();
        let cases = [
            // One corner above, two below; one below, two above; one corner on the plane.
            [
                Vector3::new(0.0, 0.0, 1.0),
                Vector3::new(1.0, 0.0, 0.0),
                Vector3::new(0.0, 1.0, -0.5),
            ],
            [
                Vector3::new(0.0, 0.0, -1.0),
                Vector3::new(1.0, 0.0, 1.0),
                Vector3::new(0.0, 1.0, 0.5),
            ],
            [
                Vector3::new(0.0, 0.0, 0.3),
                Vector3::new(1.0, 0.0, 1.0),
                Vector3::new(0.0, 1.0, -0.5),
            ],
        ];
        for t in cases {
            let mut out = Vec::new();
            split_by_plane(t, &plane, &mut out);
            let total: f64 = out.iter().map(|(_, p)| area(p)).sum();
            assert!((total - area(&t)).abs() < 1e-12, "{total} vs {}", area(&t));
            for (layer, p) in &out {
                for v in p {
                    let s = plane.side(v);
                    match *layer {
                        NEAR_LAYER => assert!(s >= -1e-12, "{s}"),
                        FAR_LAYER => assert!(s <= 1e-12, "{s}"),
                        l => panic!("layer {l}"),
                    }
                }
            }
            assert!(out.iter().any(|(l, _)| *l == NEAR_LAYER));
            assert!(out.iter().any(|(l, _)| *l == FAR_LAYER));
        }
        // In the plane (a face the disc rests on): before the disc.
        let flat = [
            Vector3::new(0.0, 0.0, 0.3),
            Vector3::new(1.0, 0.0, 0.3),
            Vector3::new(0.0, 1.0, 0.3),
        ];
        let mut out = Vec::new();
        split_by_plane(flat, &plane, &mut out);
        assert_eq!(out, vec![(FAR_LAYER, flat)]);
        // Wholly on one side: kept as it is.
        let above = [
            Vector3::new(0.0, 0.0, 1.0),
            Vector3::new(1.0, 0.0, 0.3),
            Vector3::new(0.0, 1.0, 2.0),
        ];
        let mut out = Vec::new();
        split_by_plane(above, &plane, &mut out);
        assert_eq!(out, vec![(NEAR_LAYER, above)]);
    }

    #[test]
    fn hull_2d_keeps_the_corners_of_a_square_and_drops_its_centre() {
        let h = hull_2d(vec![
            [0.0, 0.0],
            [1.0, 0.0],
            [0.5, 0.5],
            [1.0, 1.0],
            [0.0, 1.0],
        ]);
        assert_eq!(h.len(), 4);
        assert!(!h.contains(&[0.5, 0.5]));
    }
}
