//! The PNG shows what the SVG document says: a drawing of every kind of shape, its PNG
//! decoded, key pixels read back (the insides of fills in their colour, translucent fills
//! blended over what is below, strokes at their centre line, the gaps of dashes, a circle's
//! outline and disc, text in the bundled font, turned text reading upwards), and the
//! background where nothing is drawn.

use grasplan_figures::canvas::{Anchor, Canvas, Fill, Rgb, Shape, Stroke};
use grasplan_figures::PngCompression;

const W: u32 = 240;
const H: u32 = 180;
const WHITE: [u8; 3] = [255, 255, 255];

/// The PNG decoded as RGB rows (8-bit RGB, the canvas's size).
fn decoded(canvas: &Canvas, compression: PngCompression) -> Vec<u8> {
    let png = canvas.to_png(compression).unwrap();
    let mut reader = png::Decoder::new(std::io::Cursor::new(png))
        .read_info()
        .unwrap();
    let info = reader.info();
    assert_eq!((info.width, info.height), (canvas.width, canvas.height));
    assert_eq!(info.color_type, png::ColorType::Rgb);
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let frame = reader.next_frame(&mut buf).unwrap();
    buf.truncate(frame.buffer_size());
    buf
}

fn px(rgb: &[u8], x: usize, y: usize) -> [u8; 3] {
    let i = (y * W as usize + x) * 3;
    [rgb[i], rgb[i + 1], rgb[i + 2]]
}

/// Each channel within one level (8-bit rounding of a blend).
fn near(a: [u8; 3], b: [u8; 3]) -> bool {
    a.iter().zip(&b).all(|(x, y)| x.abs_diff(*y) <= 1)
}

#[test]
fn fills_and_translucent_fills_show_their_colours() {
    let mut c = Canvas::new(W, H);
    c.push(Shape::Polygon {
        points: vec![[20.3, 15.7], [120.2, 20.1], [110.6, 100.4], [25.9, 90.2]],
        fill: Some(Fill::solid(Rgb(40, 90, 200))),
        stroke: None,
    });
    // Half over the blue, half over the white background.
    c.rect(
        90.0,
        40.0,
        80.0,
        30.0,
        Some(Fill {
            color: Rgb(250, 160, 60),
            opacity: 0.5,
        }),
        None,
    );
    let rgb = decoded(&c, PngCompression::Fast);
    assert_eq!(px(&rgb, 60, 50), [40, 90, 200]);
    // 0.5 · (250, 160, 60) + 0.5 · (40, 90, 200) and + 0.5 · white.
    assert!(
        near(px(&rgb, 100, 55), [145, 125, 130]),
        "{:?}",
        px(&rgb, 100, 55)
    );
    assert!(
        near(px(&rgb, 150, 55), [252, 207, 157]),
        "{:?}",
        px(&rgb, 150, 55)
    );
    assert_eq!(px(&rgb, 200, 150), WHITE);
    assert_eq!(px(&rgb, 60, 120), WHITE);
}

#[test]
fn strokes_dashes_and_circles_are_where_the_svg_puts_them() {
    let mut c = Canvas::new(W, H);
    c.line(
        [10.0, 20.5],
        [230.0, 20.5],
        Stroke::solid(Rgb(200, 30, 30), 5.0),
    );
    c.line(
        [10.0, 60.5],
        [230.0, 60.5],
        Stroke {
            color: Rgb(0, 0, 0),
            width: 3.0,
            opacity: 1.0,
            dash: Some(10.0),
        },
    );
    c.push(Shape::Circle {
        center: [120.0, 120.0],
        radius: 40.0,
        fill: Some(Fill::solid(Rgb(20, 160, 60))),
        stroke: Some(Stroke::solid(Rgb(120, 0, 160), 4.0)),
    });
    let rgb = decoded(&c, PngCompression::High);
    // The solid line: its centre row, and nothing three pixels beyond its half-width.
    assert_eq!(px(&rgb, 100, 20), [200, 30, 30]);
    assert_eq!(px(&rgb, 100, 26), WHITE);
    // The dashes (10 on, 10 off, from x = 10, round caps of radius 1.5): dark in the middle
    // of a dash, white in the middle of a gap.
    for k in 0..10 {
        let dash = 15 + 20 * k;
        assert_eq!(px(&rgb, dash, 60), [0, 0, 0], "dash at {dash}");
        assert_eq!(px(&rgb, dash + 10, 60), WHITE, "gap at {}", dash + 10);
    }
    // The circle: its centre filled, its outline at the radius, nothing outside.
    assert_eq!(px(&rgb, 120, 120), [20, 160, 60]);
    assert_eq!(px(&rgb, 120, 100), [20, 160, 60]);
    assert_eq!(px(&rgb, 160, 120), [120, 0, 160]);
    assert_eq!(px(&rgb, 79, 120), [120, 0, 160]);
    assert_eq!(px(&rgb, 120, 166), WHITE);
    assert_eq!(px(&rgb, 170, 170), WHITE);
}

/// The box (x0, y0, x1, y1) of the pixels darker than mid-grey.
fn ink(rgb: &[u8]) -> Option<(usize, usize, usize, usize)> {
    let mut b: Option<(usize, usize, usize, usize)> = None;
    for (i, p) in rgb.chunks_exact(3).enumerate() {
        if p[0] < 128 {
            let (x, y) = (i % W as usize, i / W as usize);
            b = Some(match b {
                None => (x, y, x, y),
                Some((x0, y0, x1, y1)) => (x0.min(x), y0.min(y), x1.max(x), y1.max(y)),
            });
        }
    }
    b
}

#[test]
fn text_is_set_on_its_baseline_and_turned_text_reads_upwards() {
    let (size, text) = (16.0, "σ_min Q");
    let width = grasplan_figures::canvas::text_width(text, size);
    let mut c = Canvas::new(W, H);
    c.text([30.0, 50.0], text, size, Rgb(0, 0, 0), Anchor::Start);
    let (x0, y0, x1, y1) = ink(&decoded(&c, PngCompression::Fast)).expect("text drawn");
    // Along the baseline from x = 30, its advances long; above it by about the cap height
    // (DejaVu Sans: 0.73 em) and below by the descent of "_" (0.24 em).
    assert!((x0 as f64 - 30.0).abs() < 3.0 && (x1 as f64 - 30.0 - width).abs() < 3.0);
    assert!(
        (y0 as f64 - (50.0 - 0.73 * size)).abs() < 3.0,
        "top {y0}, expected about {}",
        50.0 - 0.73 * size
    );
    assert!(y1 as f64 > 50.0 && (y1 as f64) < 50.0 + 0.3 * size);

    let mut v = Canvas::new(W, H);
    v.push(Shape::Text {
        at: [100.0, 150.0],
        text: text.to_string(),
        size,
        color: Rgb(0, 0, 0),
        anchor: Anchor::Start,
        vertical: true,
    });
    let (x0, y0, x1, y1) = ink(&decoded(&v, PngCompression::Fast)).expect("text drawn");
    // Turned by −90° about its anchor: it runs up from y = 150, left of x = 100 above its
    // descent.
    assert!((y1 as f64 - 150.0).abs() < 3.0 && (y0 as f64 - (150.0 - width)).abs() < 3.0);
    assert!(x1 as f64 <= 100.0 + 0.3 * size && (x0 as f64 - (100.0 - 0.73 * size)).abs() < 3.0);
}

#[test]
fn a_background_colour_fills_every_pixel_nothing_covers() {
    let mut c = Canvas::new(W, H);
    c.background = Rgb(10, 200, 30);
    c.rect(0.0, 0.0, 10.0, 10.0, Some(Fill::solid(Rgb(0, 0, 0))), None);
    let rgb = decoded(&c, PngCompression::Fast);
    let background = rgb.chunks_exact(3).filter(|p| *p == [10, 200, 30]).count();
    assert_eq!(background, (W * H) as usize - 100);
}
