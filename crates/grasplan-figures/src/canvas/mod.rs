//! A 2-D drawing (polygons, polylines, circles, text, in pixels, y down) with two outputs:
//! an SVG document, and a PNG rendered from that same document by resvg (usvg + tiny-skia),
//! its text set in the bundled DejaVu Sans (`fonts/`, Bitstream Vera licence), the only font
//! resvg is given, so that PNGs look the same on every machine.

mod png_render;

use std::fmt::Write as _;

pub use png_render::PngError;

/// The bundled font (DejaVu Sans): the PNGs' only font, and the measure of the legends' text.
pub const FONT_TTF: &[u8] = include_bytes!("../../fonts/DejaVuSans.ttf");

/// The font family the SVG names (DejaVu Sans first, the PNG's font).
const SVG_FONT_FAMILY: &str = "DejaVu Sans, Verdana, Arial, sans-serif";

/// An opaque colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    /// The colour scaled by `k` (clamped to [0, 255]), for shading.
    pub fn scaled(self, k: f64) -> Rgb {
        let f = |c: u8| (c as f64 * k).round().clamp(0.0, 255.0) as u8;
        Rgb(f(self.0), f(self.1), f(self.2))
    }

    /// Linear interpolation towards `other` (t = 0: self, t = 1: other).
    pub fn mix(self, other: Rgb, t: f64) -> Rgb {
        let f = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * t).round() as u8;
        Rgb(f(self.0, other.0), f(self.1, other.1), f(self.2, other.2))
    }

    fn hex(self) -> String {
        let mut s = String::with_capacity(7);
        push_hex(&mut s, self);
        s
    }
}

/// A fill: colour and opacity in [0, 1].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fill {
    /// Colour.
    pub color: Rgb,
    /// Opacity in [0, 1].
    pub opacity: f64,
}

impl Fill {
    /// An opaque fill.
    pub fn solid(color: Rgb) -> Fill {
        Fill {
            color,
            opacity: 1.0,
        }
    }
}

/// A stroke: colour, width (px), opacity and an optional dash length (px).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stroke {
    /// Colour.
    pub color: Rgb,
    /// Width \[px\].
    pub width: f64,
    /// Opacity in [0, 1].
    pub opacity: f64,
    /// Dash and gap length \[px\], `None` for a solid line.
    pub dash: Option<f64>,
}

impl Stroke {
    /// An opaque solid stroke.
    pub fn solid(color: Rgb, width: f64) -> Stroke {
        Stroke {
            color,
            width,
            opacity: 1.0,
            dash: None,
        }
    }
}

/// Horizontal alignment of text about its anchor point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Anchor {
    /// The text starts at the point.
    Start,
    /// The text is centred on the point.
    Middle,
    /// The text ends at the point.
    End,
}

/// One drawn shape, in pixels (x right, y down).
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A closed polygon.
    Polygon {
        /// Corners.
        points: Vec<[f64; 2]>,
        /// Fill, if any.
        fill: Option<Fill>,
        /// Outline, if any.
        stroke: Option<Stroke>,
    },
    /// An opaque flat triangle of a shaded surface, drawn without anti-aliasing and outlined
    /// in its own colour (0.7 px), so that neighbouring facets leave no seams: a run of
    /// facets is one SVG group with `shape-rendering="crispEdges"`, which resvg (the PNG) and
    /// browsers honour alike.
    Facet {
        /// Corners.
        points: [[f64; 2]; 3],
        /// Colour.
        color: Rgb,
    },
    /// An open polyline (round caps and joins).
    Polyline {
        /// Points.
        points: Vec<[f64; 2]>,
        /// Stroke.
        stroke: Stroke,
    },
    /// A circle.
    Circle {
        /// Centre.
        center: [f64; 2],
        /// Radius \[px\].
        radius: f64,
        /// Fill, if any.
        fill: Option<Fill>,
        /// Outline, if any.
        stroke: Option<Stroke>,
    },
    /// One line of text; `at` is on its baseline.
    Text {
        /// Anchor point (on the baseline).
        at: [f64; 2],
        /// The text.
        text: String,
        /// Font size (em) \[px\].
        size: f64,
        /// Colour.
        color: Rgb,
        /// Alignment.
        anchor: Anchor,
        /// Turned by −90° (reading upwards), for vertical axis labels.
        vertical: bool,
    },
}

/// PNG compression: `Fast` for figures written with a plan, `High` for figures kept in a
/// repository.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PngCompression {
    /// Fast deflate (the default: figures cost little next to the plan).
    #[default]
    Fast,
    /// Smaller files, slower.
    High,
}

/// A drawing: a white (or `background`) canvas and its shapes, painted in order.
#[derive(Debug, Clone, PartialEq)]
pub struct Canvas {
    /// Width \[px\].
    pub width: u32,
    /// Height \[px\].
    pub height: u32,
    /// Background colour.
    pub background: Rgb,
    /// Shapes, back to front.
    pub shapes: Vec<Shape>,
}

/// The group around a run of facets: drawn without anti-aliasing (an anti-aliased edge shared
/// by two facets lets the background through), each facet outlined in its own colour by
/// 0.7 px (resvg's aliased fill alone leaves single pixels of what lies behind along some
/// shared edges).
const FACET_GROUP: &str =
    "<g shape-rendering=\"crispEdges\" stroke-width=\"0.7\" stroke-linejoin=\"round\">\n";

/// Appends a colour as `#rrggbb`.
fn push_hex(s: &mut String, c: Rgb) {
    const DIGITS: &[u8; 16] = b"0123456789abcdef";
    s.push('#');
    for v in [c.0, c.1, c.2] {
        s.push(DIGITS[(v >> 4) as usize] as char);
        s.push(DIGITS[(v & 15) as usize] as char);
    }
}

/// Appends a coordinate with one decimal (a tenth of a pixel, rounded half away from zero),
/// without "-0.0".
fn push_num(s: &mut String, v: f64) {
    let tenths = v * 10.0;
    if !tenths.is_finite() || tenths.abs() > 1e15 {
        let _ = write!(s, "{v:.1}");
        return;
    }
    // Rounded by hand (a cast truncates; no libm call): this runs for every corner of every
    // facet.
    let a = tenths.abs();
    let whole = a as u64;
    let n = if a - whole as f64 >= 0.5 {
        whole + 1
    } else {
        whole
    };
    let mut digits = [0u8; 24];
    let mut k = digits.len();
    k -= 1;
    digits[k] = b'0' + (n % 10) as u8;
    k -= 1;
    digits[k] = b'.';
    let mut m = n / 10;
    loop {
        k -= 1;
        digits[k] = b'0' + (m % 10) as u8;
        m /= 10;
        if m == 0 {
            break;
        }
    }
    if tenths < 0.0 && n > 0 {
        k -= 1;
        digits[k] = b'-';
    }
    s.push_str(std::str::from_utf8(&digits[k..]).unwrap_or("0.0"));
}

/// A coordinate with one decimal.
fn num(v: f64) -> String {
    let mut s = String::new();
    push_num(&mut s, v);
    s
}

fn points_attr(points: &[[f64; 2]]) -> String {
    let mut s = String::with_capacity(points.len() * 12);
    for (i, p) in points.iter().enumerate() {
        if i > 0 {
            s.push(' ');
        }
        push_num(&mut s, p[0]);
        s.push(',');
        push_num(&mut s, p[1]);
    }
    s
}

/// `text` as XML character data: markup escaped, and the characters XML 1.0 does not allow
/// (control characters but tab, line feed and carriage return; U+FFFE, U+FFFF) replaced by
/// U+FFFD, so that a task's name cannot make the document unreadable.
fn escape(text: &str) -> String {
    let mut s = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => s.push_str("&amp;"),
            '<' => s.push_str("&lt;"),
            '>' => s.push_str("&gt;"),
            '"' => s.push_str("&quot;"),
            '\t' | '\n' | '\r' => s.push(c),
            c if (c as u32) < 0x20 || c == '\u{fffe}' || c == '\u{ffff}' => s.push('\u{fffd}'),
            c => s.push(c),
        }
    }
    s
}

fn fill_attr(fill: Option<Fill>) -> String {
    match fill {
        None => " fill=\"none\"".to_string(),
        Some(f) if f.opacity >= 1.0 => format!(" fill=\"{}\"", f.color.hex()),
        Some(f) => format!(
            " fill=\"{}\" fill-opacity=\"{:.3}\"",
            f.color.hex(),
            f.opacity
        ),
    }
}

fn stroke_attr(stroke: Option<Stroke>) -> String {
    match stroke {
        None => String::new(),
        Some(s) => {
            let mut a = format!(
                " stroke=\"{}\" stroke-width=\"{}\" stroke-linecap=\"round\" stroke-linejoin=\"round\"",
                s.color.hex(),
                num(s.width)
            );
            if s.opacity < 1.0 {
                let _ = write!(a, " stroke-opacity=\"{:.3}\"", s.opacity);
            }
            if let Some(d) = s.dash {
                let _ = write!(a, " stroke-dasharray=\"{} {}\"", num(d), num(d));
            }
            a
        }
    }
}

impl Canvas {
    /// An empty canvas.
    pub fn new(width: u32, height: u32) -> Canvas {
        Canvas {
            width,
            height,
            background: Rgb(255, 255, 255),
            shapes: Vec::new(),
        }
    }

    /// Adds a shape on top.
    pub fn push(&mut self, shape: Shape) {
        self.shapes.push(shape);
    }

    /// Adds a line of text.
    pub fn text(
        &mut self,
        at: [f64; 2],
        text: impl Into<String>,
        size: f64,
        color: Rgb,
        anchor: Anchor,
    ) {
        self.push(Shape::Text {
            at,
            text: text.into(),
            size,
            color,
            anchor,
            vertical: false,
        });
    }

    /// Adds a straight line.
    pub fn line(&mut self, a: [f64; 2], b: [f64; 2], stroke: Stroke) {
        self.push(Shape::Polyline {
            points: vec![a, b],
            stroke,
        });
    }

    /// Adds an axis-aligned rectangle from its top-left corner and size.
    pub fn rect(
        &mut self,
        x: f64,
        y: f64,
        w: f64,
        h: f64,
        fill: Option<Fill>,
        stroke: Option<Stroke>,
    ) {
        self.push(Shape::Polygon {
            points: vec![[x, y], [x + w, y], [x + w, y + h], [x, y + h]],
            fill,
            stroke,
        });
    }

    /// Adds an opaque axis-aligned rectangle as two facets (crisp and cheap in the PNG).
    pub fn facet_rect(&mut self, x: f64, y: f64, w: f64, h: f64, color: Rgb) {
        let (a, b, c, d) = ([x, y], [x + w, y], [x + w, y + h], [x, y + h]);
        self.push(Shape::Facet {
            points: [a, b, c],
            color,
        });
        self.push(Shape::Facet {
            points: [a, c, d],
            color,
        });
    }

    /// The drawing as an SVG document.
    pub fn to_svg(&self) -> String {
        let mut s = String::with_capacity(256 + 96 * self.shapes.len());
        let _ = writeln!(
            s,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">",
            w = self.width,
            h = self.height
        );
        let _ = writeln!(
            s,
            "<rect width=\"{}\" height=\"{}\" fill=\"{}\"/>",
            self.width,
            self.height,
            self.background.hex()
        );
        let mut in_facets = false;
        for shape in &self.shapes {
            if in_facets && !matches!(shape, Shape::Facet { .. }) {
                s.push_str("</g>\n");
                in_facets = false;
            }
            match shape {
                Shape::Polygon {
                    points,
                    fill,
                    stroke,
                } => {
                    let _ = writeln!(
                        s,
                        "<polygon points=\"{}\"{}{}/>",
                        points_attr(points),
                        fill_attr(*fill),
                        stroke_attr(*stroke)
                    );
                }
                Shape::Facet { points, color } => {
                    // A run of facets shares its rendering (no anti-aliasing) in one group.
                    if !in_facets {
                        s.push_str(FACET_GROUP);
                        in_facets = true;
                    }
                    s.push_str("<polygon points=\"");
                    for (i, p) in points.iter().enumerate() {
                        if i > 0 {
                            s.push(' ');
                        }
                        push_num(&mut s, p[0]);
                        s.push(',');
                        push_num(&mut s, p[1]);
                    }
                    s.push_str("\" fill=\"");
                    push_hex(&mut s, *color);
                    s.push_str("\" stroke=\"");
                    push_hex(&mut s, *color);
                    s.push_str("\"/>\n");
                }
                Shape::Polyline { points, stroke } => {
                    let _ = writeln!(
                        s,
                        "<polyline points=\"{}\" fill=\"none\"{}/>",
                        points_attr(points),
                        stroke_attr(Some(*stroke))
                    );
                }
                Shape::Circle {
                    center,
                    radius,
                    fill,
                    stroke,
                } => {
                    let _ = writeln!(
                        s,
                        "<circle cx=\"{}\" cy=\"{}\" r=\"{}\"{}{}/>",
                        num(center[0]),
                        num(center[1]),
                        num(*radius),
                        fill_attr(*fill),
                        stroke_attr(*stroke)
                    );
                }
                Shape::Text {
                    at,
                    text,
                    size,
                    color,
                    anchor,
                    vertical,
                } => {
                    let anchor = match anchor {
                        Anchor::Start => "start",
                        Anchor::Middle => "middle",
                        Anchor::End => "end",
                    };
                    let rotate = if *vertical {
                        format!(" transform=\"rotate(-90 {} {})\"", num(at[0]), num(at[1]))
                    } else {
                        String::new()
                    };
                    let _ = writeln!(
                        s,
                        "<text x=\"{}\" y=\"{}\" font-family=\"{}\" font-size=\"{}\" fill=\"{}\" text-anchor=\"{}\"{}>{}</text>",
                        num(at[0]),
                        num(at[1]),
                        SVG_FONT_FAMILY,
                        num(*size),
                        color.hex(),
                        anchor,
                        rotate,
                        escape(text)
                    );
                }
            }
        }
        if in_facets {
            s.push_str("</g>\n");
        }
        s.push_str("</svg>\n");
        s
    }

    /// The drawing rendered from its SVG document ([`Canvas::to_svg`]), as RGB rows of
    /// `width` pixels.
    pub fn to_rgb(&self) -> Result<Vec<u8>, PngError> {
        png_render::rgb(self)
    }

    /// The drawing as a PNG file (8-bit RGB), rendered from its SVG document.
    pub fn to_png(&self, compression: PngCompression) -> Result<Vec<u8>, PngError> {
        png_render::png(self, compression)
    }
}

/// Width of `text` at `size` in the bundled font \[px\]: the sum of the glyphs' advances
/// (without kerning, which moves DejaVu Sans's glyphs by a small fraction of a pixel at the
/// legends' sizes).
pub fn text_width(text: &str, size: f64) -> f64 {
    use skrifa::instance::{LocationRef, Size};
    use skrifa::MetadataProvider as _;
    let Ok(font) = skrifa::FontRef::new(FONT_TTF) else {
        return 0.0;
    };
    let charmap = font.charmap();
    let metrics = font.glyph_metrics(Size::new(size as f32), LocationRef::default());
    text.chars()
        .map(|c| {
            let id = charmap.map(c).unwrap_or_default();
            metrics.advance_width(id).unwrap_or(0.0) as f64
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_filled_rectangle_colours_its_inside_and_not_its_outside() {
        let mut c = Canvas::new(40, 30);
        c.rect(
            10.0,
            5.0,
            20.0,
            10.0,
            Some(Fill::solid(Rgb(200, 10, 20))),
            None,
        );
        let rgb = c.to_rgb().unwrap();
        let px = |x: usize, y: usize| &rgb[(y * 40 + x) * 3..(y * 40 + x) * 3 + 3];
        assert_eq!(px(20, 10), &[200, 10, 20]);
        assert_eq!(px(5, 10), &[255, 255, 255]);
        assert_eq!(px(20, 20), &[255, 255, 255]);
    }

    #[test]
    fn a_facet_colours_its_inside_and_not_its_outside() {
        let mut c = Canvas::new(20, 20);
        c.push(Shape::Facet {
            points: [[0.0, 0.0], [20.0, 0.0], [0.0, 20.0]],
            color: Rgb(0, 0, 255),
        });
        let rgb = c.to_rgb().unwrap();
        let px = |x: usize, y: usize| &rgb[(y * 20 + x) * 3..(y * 20 + x) * 3 + 3];
        assert_eq!(px(5, 5), &[0, 0, 255]);
        assert_eq!(px(3, 14), &[0, 0, 255]);
        assert_eq!(px(11, 11), &[255, 255, 255]);
        assert_eq!(px(19, 19), &[255, 255, 255]);
    }

    /// A strip of facets (two per cell, corners off the pixel grid, slanted shared edges)
    /// of one colour: no pixel inside it shows the background through a seam.
    #[test]
    fn neighbouring_facets_leave_no_seam() {
        let (w, h) = (64u32, 40u32);
        let mut c = Canvas::new(w, h);
        let color = Rgb(40, 90, 160);
        let (x0, y0, y1) = (3.3, 4.7, 35.2);
        let xs: Vec<f64> = (0..=8).map(|i| x0 + 7.13 * i as f64).collect();
        for k in 0..8 {
            // Each cell a trapezoid split along a diagonal; the cells' top edges rise.
            let (a, b) = (
                [xs[k], y0 + 0.37 * k as f64],
                [xs[k + 1], y0 + 0.37 * (k + 1) as f64],
            );
            let (d, e) = ([xs[k] + 0.61, y1], [xs[k + 1] + 0.61, y1]);
            c.push(Shape::Facet {
                points: [a, b, e],
                color,
            });
            c.push(Shape::Facet {
                points: [a, e, d],
                color,
            });
        }
        let rgb = c.to_rgb().unwrap();
        let mut off = Vec::new();
        for y in 10..34 {
            for x in 6..60 {
                let i = (y * w as usize + x) * 3;
                if rgb[i..i + 3] != [color.0, color.1, color.2] {
                    off.push((x, y, rgb[i..i + 3].to_vec()));
                }
            }
        }
        assert!(
            off.is_empty(),
            "{} seam pixels, e.g. {:?}",
            off.len(),
            &off[..off.len().min(5)]
        );
    }

    #[test]
    fn text_is_drawn_in_the_png_with_the_bundled_font() {
        let mut c = Canvas::new(120, 40);
        c.text([10.0, 30.0], "σ Q φ", 20.0, Rgb(0, 0, 0), Anchor::Start);
        let rgb = c.to_rgb().unwrap();
        let dark = rgb.chunks_exact(3).filter(|p| p[0] < 100).count();
        assert!(dark > 30, "{dark} dark pixels");
    }

    /// The columns of `rgb` (rows of `w` pixels) that hold a dark pixel: first and last.
    fn dark_columns(rgb: &[u8], w: usize) -> (usize, usize) {
        let cols: Vec<usize> = rgb
            .chunks_exact(3)
            .enumerate()
            .filter(|(_, p)| p[0] < 128)
            .map(|(i, _)| i % w)
            .collect();
        (*cols.iter().min().unwrap(), *cols.iter().max().unwrap())
    }

    /// The legends place their entries by `text_width`: the width of the text resvg draws.
    #[test]
    fn text_width_is_the_width_of_the_drawn_text() {
        let (text, size) = ("Q = 0.482 (task b)", 12.0);
        let width = text_width(text, size);
        for (anchor, x) in [
            (Anchor::Start, 20.0),
            (Anchor::End, 180.0),
            (Anchor::Middle, 100.0),
        ] {
            let mut c = Canvas::new(200, 30);
            c.text([x, 20.0], text, size, Rgb(0, 0, 0), anchor);
            let (first, last) = dark_columns(&c.to_rgb().unwrap(), 200);
            let start = match anchor {
                Anchor::Start => x,
                Anchor::End => x - width,
                Anchor::Middle => x - width / 2.0,
            };
            // The ink lies within the advances, less the side bearings (about a pixel).
            assert!(
                (first as f64 - start).abs() < 2.0
                    && (last as f64 + 1.0 - (start + width)).abs() < 2.0,
                "{anchor:?}: ink {first}..={last}, advances {start:.1}..{:.1}",
                start + width
            );
        }
    }

    #[test]
    fn text_with_control_characters_still_makes_a_readable_svg_and_a_png() {
        let mut c = Canvas::new(60, 20);
        c.text(
            [2.0, 15.0],
            "a\u{1}b\u{1b}c",
            10.0,
            Rgb(0, 0, 0),
            Anchor::Start,
        );
        assert!(c.to_svg().contains("a\u{fffd}b\u{fffd}c"));
        assert!(c.to_png(PngCompression::Fast).is_ok());
    }

    #[test]
    fn coordinates_have_one_decimal_rounded_half_away_from_zero_and_no_minus_zero() {
        let cases = [
            (0.0, "0.0"),
            (-0.0, "0.0"),
            (-0.04, "0.0"),
            (-0.05, "-0.1"),
            (0.25, "0.3"),
            (12.34, "12.3"),
            (-12.35, "-12.4"),
            (799.96, "800.0"),
            (1234567.891, "1234567.9"),
        ];
        for (v, text) in cases {
            let mut s = String::new();
            push_num(&mut s, v);
            assert_eq!(s, text, "{v}");
        }
    }

    #[test]
    fn svg_escapes_text_and_writes_every_shape() {
        let mut c = Canvas::new(10, 10);
        c.text([1.0, 1.0], "a < b & c", 10.0, Rgb(0, 0, 0), Anchor::Middle);
        c.line([0.0, 0.0], [1.0, -0.0], Stroke::solid(Rgb(1, 2, 3), 1.0));
        let svg = c.to_svg();
        assert!(svg.contains("a &lt; b &amp; c"));
        assert!(svg.contains("points=\"0.0,0.0 1.0,0.0\""));
        assert!(svg.ends_with("</svg>\n"));
    }

    #[test]
    fn png_has_the_signature_and_decodes_to_the_canvas_size() {
        let c = Canvas::new(7, 5);
        let png = c.to_png(PngCompression::Fast).unwrap();
        let dec = png::Decoder::new(std::io::Cursor::new(png));
        let reader = dec.read_info().unwrap();
        assert_eq!((reader.info().width, reader.info().height), (7, 5));
    }

    fn decoded(png: Vec<u8>) -> Vec<u8> {
        let mut reader = png::Decoder::new(std::io::Cursor::new(png))
            .read_info()
            .unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        buf.truncate(info.buffer_size());
        buf
    }

    #[test]
    fn pngs_drawn_one_after_another_keep_nothing_of_the_previous_one() {
        // A large drawing, then a smaller one with another background: nothing of the first
        // may show through.
        let mut big = Canvas::new(64, 48);
        big.rect(0.0, 0.0, 64.0, 48.0, Some(Fill::solid(Rgb(0, 0, 0))), None);
        let mut small = Canvas::new(13, 7);
        small.background = Rgb(10, 200, 30);
        small.push(Shape::Facet {
            points: [[0.0, 0.0], [13.0, 0.0], [0.0, 7.0]],
            color: Rgb(250, 1, 2),
        });
        for c in [&big, &small, &big, &small] {
            let rgb = c.to_rgb().unwrap();
            assert_eq!(decoded(c.to_png(PngCompression::Fast).unwrap()), rgb);
            assert_eq!(decoded(c.to_png(PngCompression::High).unwrap()), rgb);
        }
        // The corner away from the facet.
        let corner = (6 * 13 + 12) * 3;
        assert_eq!(&small.to_rgb().unwrap()[corner..corner + 3], &[10, 200, 30]);
    }

    #[test]
    fn svg_groups_runs_of_facets_without_anti_aliasing() {
        let mut c = Canvas::new(10, 10);
        let facet = |color| Shape::Facet {
            points: [[0.0, 0.0], [5.0, 0.0], [0.0, 5.0]],
            color,
        };
        c.push(facet(Rgb(255, 0, 16)));
        c.push(facet(Rgb(1, 2, 3)));
        c.line([0.0, 0.0], [1.0, 1.0], Stroke::solid(Rgb(1, 2, 3), 1.0));
        c.push(facet(Rgb(171, 205, 239)));
        let svg = c.to_svg();
        assert_eq!(svg.matches(FACET_GROUP).count(), 2);
        assert_eq!(svg.matches("</g>").count(), 2);
        assert!(svg.contains(
            "<polygon points=\"0.0,0.0 5.0,0.0 0.0,5.0\" fill=\"#ff0010\" stroke=\"#ff0010\"/>"
        ));
        assert!(svg.contains("fill=\"#abcdef\""));
        // The line is outside the groups.
        let line = svg.find("<polyline").unwrap();
        let first_close = svg.find("</g>").unwrap();
        assert!(first_close < line && line < svg.rfind(FACET_GROUP).unwrap());
    }
}
