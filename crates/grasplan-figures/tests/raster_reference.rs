//! The crate's own PNG rasteriser against tiny-skia, a general anti-aliasing rasteriser:
//! filled polygons, strokes (round caps and joins, translucent), discs and circle outlines
//! drawn by both agree pixel for pixel to within the differences of two anti-aliasing
//! schemes (exact area coverage here, 4× supersampling in tiny-skia). Facets (opaque,
//! pixel centres) and text (the bundled font through ab_glyph) have tests of their own.

use grasplan_figures::canvas::{Canvas, Fill, Rgb, Shape, Stroke};

const W: u32 = 240;
const H: u32 = 180;

fn paint(c: Rgb, opacity: f64) -> tiny_skia::Paint<'static> {
    let mut p = tiny_skia::Paint::default();
    p.set_color_rgba8(c.0, c.1, c.2, (opacity * 255.0).round() as u8);
    p.anti_alias = true;
    p
}

fn path(points: &[[f64; 2]], close: bool) -> tiny_skia::Path {
    let mut pb = tiny_skia::PathBuilder::new();
    pb.move_to(points[0][0] as f32, points[0][1] as f32);
    for p in &points[1..] {
        pb.line_to(p[0] as f32, p[1] as f32);
    }
    if close {
        pb.close();
    }
    pb.finish().unwrap()
}

fn stroke_style(s: &Stroke) -> tiny_skia::Stroke {
    tiny_skia::Stroke {
        width: s.width as f32,
        line_cap: tiny_skia::LineCap::Round,
        line_join: tiny_skia::LineJoin::Round,
        ..tiny_skia::Stroke::default()
    }
}

/// Fills and outlines `p` as the canvas does.
fn draw(
    pm: &mut tiny_skia::Pixmap,
    p: &tiny_skia::Path,
    fill: Option<&Fill>,
    stroke: Option<&Stroke>,
) {
    let id = tiny_skia::Transform::identity();
    if let Some(f) = fill {
        pm.fill_path(
            p,
            &paint(f.color, f.opacity),
            tiny_skia::FillRule::Winding,
            id,
            None,
        );
    }
    if let Some(s) = stroke {
        pm.stroke_path(p, &paint(s.color, s.opacity), &stroke_style(s), id, None);
    }
}

/// The shapes drawn with tiny-skia onto the canvas's background, as RGB rows.
fn reference(canvas: &Canvas) -> Vec<u8> {
    let mut pm = tiny_skia::Pixmap::new(W, H).unwrap();
    let bg = canvas.background;
    pm.fill(tiny_skia::Color::from_rgba8(bg.0, bg.1, bg.2, 255));
    for shape in &canvas.shapes {
        match shape {
            Shape::Polygon {
                points,
                fill,
                stroke,
            } => draw(&mut pm, &path(points, true), fill.as_ref(), stroke.as_ref()),
            Shape::Polyline { points, stroke } => {
                draw(&mut pm, &path(points, false), None, Some(stroke))
            }
            Shape::Circle {
                center,
                radius,
                fill,
                stroke,
            } => {
                let p = tiny_skia::PathBuilder::from_circle(
                    center[0] as f32,
                    center[1] as f32,
                    *radius as f32,
                )
                .unwrap();
                draw(&mut pm, &p, fill.as_ref(), stroke.as_ref());
            }
            other => panic!("not compared here: {other:?}"),
        }
    }
    pm.data()
        .chunks_exact(4)
        .flat_map(|px| [px[0], px[1], px[2]])
        .collect()
}

fn compare(canvas: &Canvas, what: &str) {
    let ours = canvas.to_rgb();
    let theirs = reference(canvas);
    assert_eq!(ours.len(), theirs.len());
    let diffs: Vec<u32> = ours
        .iter()
        .zip(&theirs)
        .map(|(a, b)| (*a as i32 - *b as i32).unsigned_abs())
        .collect();
    let mean = diffs.iter().sum::<u32>() as f64 / diffs.len() as f64;
    let large = diffs.iter().filter(|&&d| d > 40).count() as f64 / diffs.len() as f64;
    let max = diffs.iter().max().copied().unwrap_or(0);
    // Edge pixels differ by the two schemes' coverage estimates; interiors must agree. (As
    // measured: mean 0.10–0.31 levels, at most 0.14 % of channels off by more than 40, largest
    // 27–64; the same drawings shifted by one pixel give a mean of 1.4–6.7 and 235.)
    assert!(mean < 0.6, "{what}: mean difference {mean:.3} levels");
    assert!(
        large < 0.003,
        "{what}: {:.3} % of channels differ by > 40",
        100.0 * large
    );
    assert!(max < 100, "{what}: largest difference {max}");
}

fn canvas(shapes: Vec<Shape>) -> Canvas {
    let mut c = Canvas::new(W, H);
    for s in shapes {
        c.push(s);
    }
    c
}

#[test]
fn filled_polygons_agree_with_tiny_skia() {
    compare(
        &canvas(vec![
            Shape::Polygon {
                points: vec![[20.3, 15.7], [200.2, 40.1], [120.6, 160.4], [35.9, 120.2]],
                fill: Some(Fill::solid(Rgb(40, 90, 200))),
                stroke: None,
            },
            Shape::Polygon {
                points: vec![[60.0, 30.0], [230.5, 90.25], [90.0, 170.0]],
                fill: Some(Fill {
                    color: Rgb(250, 160, 60),
                    opacity: 0.5,
                }),
                stroke: None,
            },
            // A concave star (non-zero winding).
            Shape::Polygon {
                points: (0..10)
                    .map(|k| {
                        let a = k as f64 * std::f64::consts::PI / 5.0;
                        let r = if k % 2 == 0 { 50.0 } else { 20.0 };
                        [170.0 + r * a.cos(), 60.0 + r * a.sin()]
                    })
                    .collect(),
                fill: Some(Fill::solid(Rgb(20, 140, 60))),
                stroke: None,
            },
        ]),
        "polygons",
    );
}

#[test]
fn strokes_agree_with_tiny_skia() {
    compare(
        &canvas(vec![
            Shape::Polyline {
                points: vec![[10.0, 170.0], [60.5, 20.5], [110.0, 150.0], [230.0, 30.0]],
                stroke: Stroke::solid(Rgb(200, 30, 30), 6.0),
            },
            Shape::Polyline {
                points: vec![[15.0, 20.0], [225.0, 160.0]],
                stroke: Stroke {
                    color: Rgb(30, 30, 200),
                    width: 11.0,
                    opacity: 0.45,
                    dash: None,
                },
            },
            Shape::Polyline {
                points: (0..200)
                    .map(|k| {
                        let t = k as f64 / 199.0;
                        [10.0 + 220.0 * t, 90.0 + 50.0 * (9.0 * t).sin()]
                    })
                    .collect(),
                stroke: Stroke::solid(Rgb(10, 10, 10), 1.5),
            },
            Shape::Polygon {
                points: vec![[30.0, 30.0], [90.0, 35.0], [70.0, 80.0]],
                fill: None,
                stroke: Some(Stroke::solid(Rgb(120, 0, 160), 3.0)),
            },
        ]),
        "strokes",
    );
}

#[test]
fn discs_and_circles_agree_with_tiny_skia() {
    compare(
        &canvas(vec![
            Shape::Circle {
                center: [60.3, 70.7],
                radius: 40.0,
                fill: Some(Fill::solid(Rgb(200, 40, 40))),
                stroke: Some(Stroke::solid(Rgb(20, 20, 20), 2.0)),
            },
            Shape::Circle {
                center: [150.0, 90.0],
                radius: 55.5,
                fill: Some(Fill {
                    color: Rgb(40, 160, 220),
                    opacity: 0.35,
                }),
                stroke: None,
            },
            Shape::Circle {
                center: [200.5, 40.5],
                radius: 3.2,
                fill: Some(Fill::solid(Rgb(0, 0, 0))),
                stroke: None,
            },
        ]),
        "circles",
    );
}
