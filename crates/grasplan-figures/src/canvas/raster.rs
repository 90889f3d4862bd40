//! The pixels of a [`Canvas`](super::Canvas): its shapes painted in order into 8-bit RGB
//! rows (the background is opaque, so there is no alpha channel to drop before the PNG).
//!
//! - **Facets** are filled without anti-aliasing: the pixels whose centres lie in the
//!   triangle (closed), one span per row from edges stepped with slopes computed once per
//!   triangle.
//! - **Everything else** is anti-aliased through a coverage mask in [0, 1] over the shape's
//!   bounding box (clipped to the canvas), blended once in the shape's colour and opacity, so
//!   a translucent shape is as translucent where its pieces overlap:
//!   - a filled polygon: the exact area of each pixel inside it (signed-area accumulation,
//!     `ab_glyph_rasterizer`), after clipping it to the canvas;
//!   - a stroke (round caps and joins, as in the SVG): the union (maximum) of the coverage
//!     of its segments' capsules. A pixel whose centre is at distance e from the centre line
//!     of a stroke of half-width h is covered `C(h − e) − C(−h − e)`, C(s) = clamp(s + ½, 0,
//!     1): the exact box-filter coverage of a strip across a pixel's axis, so a line thinner
//!     than a pixel is as light as its width. Dashes (dash = gap = d) run along the arc
//!     length from the first point, each with round caps;
//!   - a disc: `C(r − d)` (d from the centre); a circle's outline: the strip formula with
//!     e = |d − r|;
//!   - text: cached glyph bitmaps of the bundled font (ab_glyph).
//!
//! Blending is in integers: `(c·a + d·(255 − a) + 127) / 255` per channel, a = coverage ×
//! opacity in 1/255. Every step is serial and exact in its inputs, so a drawing gives the
//! same bytes on every thread and run.

use super::{font, px_scale, text_width, Anchor, Rgb};
use ab_glyph::{Font, PxScale, ScaleFont};
use std::cell::RefCell;
use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};
use std::sync::{Arc, Mutex, OnceLock};

/// C(s) = clamp(s + ½, 0, 1): the coverage of a pixel by a half-plane whose edge is at signed
/// distance s beyond the pixel's centre (exact for an edge along a pixel axis).
#[inline]
fn edge_coverage(s: f64) -> f64 {
    (s + 0.5).clamp(0.0, 1.0)
}

/// The coverage of a pixel whose centre is at distance `e` from the centre line of a strip of
/// half-width `hw`.
#[inline]
fn strip_coverage(e: f64, hw: f64) -> f64 {
    edge_coverage(hw - e) - edge_coverage(-hw - e)
}

/// Pixel coordinates are clamped to ±2⁶² before rounding, so that ±1 cannot overflow.
const PIXEL_LIMIT: f64 = 4.6e18;

/// ⌊v⌋ (without a libm call), saturating at ±2⁶²; NaN gives 0.
#[inline]
fn floor_i64(v: f64) -> i64 {
    let v = v.clamp(-PIXEL_LIMIT, PIXEL_LIMIT);
    let t = v as i64;
    if (t as f64) > v {
        t - 1
    } else {
        t
    }
}

/// ⌈v⌉, saturating at ±2⁶²; NaN gives 0.
#[inline]
fn ceil_i64(v: f64) -> i64 {
    let v = v.clamp(-PIXEL_LIMIT, PIXEL_LIMIT);
    let t = v as i64;
    if (t as f64) < v {
        t + 1
    } else {
        t
    }
}

/// Coordinates beyond this many pixels from the canvas are not drawn (they would overflow
/// the integer pixel arithmetic); the figures' shapes are all on their canvas.
const FAR: f64 = 1e9;

/// The reusable buffers of a rasterisation: the coverage mask and the polygon rasteriser.
/// Kept per thread from one PNG to the next.
#[derive(Default)]
pub(super) struct Scratch {
    /// Coverage, row-major over the current mask's box; all zero between shapes.
    coverage: Vec<f32>,
    /// Runs (mask row, columns `[lo, hi)`) that may hold non-zero coverage; they may overlap
    /// (blending clears what it blends, so a pixel is blended once).
    runs: Vec<(usize, usize, usize)>,
    /// The polygon rasteriser (signed-area accumulation).
    polygon: Option<ab_glyph_rasterizer::Rasterizer>,
}

/// An RGB image being painted, with the scratch buffers of its masks.
pub(super) struct Pixels<'a> {
    width: usize,
    height: usize,
    rgb: &'a mut [u8],
    scratch: &'a mut Scratch,
    /// The current mask's box: its top-left pixel and size.
    mask_x0: usize,
    mask_y0: usize,
    mask_w: usize,
    mask_h: usize,
}

impl<'a> Pixels<'a> {
    /// An image of `width` × `height` pixels in `rgb` (exactly 3 bytes a pixel), filled with
    /// `background`.
    pub(super) fn new(
        width: usize,
        height: usize,
        rgb: &'a mut [u8],
        scratch: &'a mut Scratch,
        background: Rgb,
    ) -> Pixels<'a> {
        debug_assert_eq!(rgb.len(), width * height * 3);
        let row = width * 3;
        for px in rgb[..row].chunks_exact_mut(3) {
            px.copy_from_slice(&[background.0, background.1, background.2]);
        }
        for y in 1..height {
            rgb.copy_within(0..row, y * row);
        }
        Pixels {
            width,
            height,
            rgb,
            scratch,
            mask_x0: 0,
            mask_y0: 0,
            mask_w: 0,
            mask_h: 0,
        }
    }

    /// Fills the pixels whose centres lie in the triangle (either orientation), opaque.
    pub(super) fn fill_triangle(&mut self, p: &[[f64; 2]; 3], color: Rgb) {
        if !p.iter().all(|q| q[0].abs() < FAR && q[1].abs() < FAR) {
            return;
        }
        // Sorted by y: a on top, c at the bottom.
        let mut v = *p;
        if v[1][1] < v[0][1] {
            v.swap(0, 1);
        }
        if v[2][1] < v[1][1] {
            v.swap(1, 2);
        }
        if v[1][1] < v[0][1] {
            v.swap(0, 1);
        }
        let [a, b, c] = v;
        let h = self.height as i64;
        // Rows whose centre y + ½ is in [a.y, c.y].
        let y_lo = ceil_i64(a[1] - 0.5).max(0);
        let y_hi = floor_i64(c[1] - 0.5).min(h - 1);
        if y_lo > y_hi {
            return;
        }
        let px = [color.0, color.1, color.2];
        if c[1] == a[1] {
            // Flat: the row through all three corners.
            let (x0, x1) = (a[0].min(b[0]).min(c[0]), a[0].max(b[0]).max(c[0]));
            return self.span(y_lo, x0, x1, px);
        }
        // x along an edge at the row's centre height, x0 + (y + ½ − y0) · slope. The long
        // edge a–c is on one side for every row (the other edges meet it only at a and c).
        let long = (c[0] - a[0]) / (c[1] - a[1]);
        let long_left = a[0] + (b[1] - a[1]) * long <= b[0];
        let w = self.width as i64;
        let row_span = |rgb: &mut [u8], y: i64, xl: f64, xs: f64| {
            let (x0, x1) = if long_left { (xl, xs) } else { (xs, xl) };
            let xa = ceil_i64(x0 - 0.5).max(0);
            let xb = floor_i64(x1 - 0.5).min(w - 1);
            if xa <= xb {
                let at = (y * w) as usize * 3;
                fill_rgb(&mut rgb[at + xa as usize * 3..at + xb as usize * 3 + 3], px);
            }
        };
        // Rows above b (a.y ≤ y + ½ < b.y): the long edge and a–b.
        let y_mid = ceil_i64(b[1] - 0.5).clamp(y_lo, y_hi + 1);
        if y_mid > y_lo {
            let upper = (b[0] - a[0]) / (b[1] - a[1]);
            let dy0 = y_lo as f64 + 0.5 - a[1];
            let (mut xl, mut xs) = (a[0] + dy0 * long, a[0] + dy0 * upper);
            for y in y_lo..y_mid {
                row_span(self.rgb, y, xl, xs);
                xl += long;
                xs += upper;
            }
        }
        // Rows from b down (b.y ≤ y + ½ ≤ c.y): the long edge and b–c; at y + ½ = a.y = b.y
        // this spans a.x to b.x, the horizontal top edge.
        if c[1] > b[1] {
            let lower = (c[0] - b[0]) / (c[1] - b[1]);
            let cy0 = y_mid as f64 + 0.5;
            let (mut xl, mut xs) = (a[0] + (cy0 - a[1]) * long, b[0] + (cy0 - b[1]) * lower);
            for y in y_mid..=y_hi {
                row_span(self.rgb, y, xl, xs);
                xl += long;
                xs += lower;
            }
        } else if y_mid <= y_hi {
            // y + ½ = b.y = c.y: the horizontal bottom edge.
            let xl = a[0] + (b[1] - a[1]) * long;
            self.span(y_mid, b[0].min(c[0]).min(xl), b[0].max(c[0]).max(xl), px);
        }
    }

    /// Fills the pixels of row `y` whose centres are in [x0, x1], opaque.
    #[inline]
    fn span(&mut self, y: i64, x0: f64, x1: f64, px: [u8; 3]) {
        let xa = ceil_i64(x0 - 0.5).max(0);
        let xb = floor_i64(x1 - 0.5).min(self.width as i64 - 1);
        if xa <= xb {
            let at = y as usize * self.width * 3;
            fill_rgb(
                &mut self.rgb[at + xa as usize * 3..at + xb as usize * 3 + 3],
                px,
            );
        }
    }

    /// Starts a mask over the pixels meeting the box [lo, hi] (canvas coordinates), clipped to
    /// the canvas; `false` when nothing of it is on the canvas.
    fn start_mask(&mut self, lo: [f64; 2], hi: [f64; 2]) -> bool {
        if !(lo[0] < FAR && lo[1] < FAR && hi[0] > -FAR && hi[1] > -FAR) {
            return false;
        }
        let x0 = floor_i64(lo[0].max(0.0)).max(0);
        let y0 = floor_i64(lo[1].max(0.0)).max(0);
        let x1 = ceil_i64(hi[0].min(self.width as f64)).min(self.width as i64);
        let y1 = ceil_i64(hi[1].min(self.height as f64)).min(self.height as i64);
        if x0 >= x1 || y0 >= y1 {
            return false;
        }
        let (w, h) = ((x1 - x0) as usize, (y1 - y0) as usize);
        (self.mask_x0, self.mask_y0, self.mask_w, self.mask_h) = (x0 as usize, y0 as usize, w, h);
        let s = &mut *self.scratch;
        if s.coverage.len() < w * h {
            s.coverage.resize(w * h, 0.0);
        }
        s.runs.clear();
        true
    }

    /// Raises the mask's coverage at canvas pixels (x, y) for x in [xa, xb] by `cov(cx, cy)`
    /// of their centres (pixels outside the mask are skipped).
    fn cover_row(&mut self, y: i64, xa: i64, xb: i64, cov: impl Fn(f64, f64) -> f64) {
        let (mx0, my0) = (self.mask_x0 as i64, self.mask_y0 as i64);
        let (mw, mh) = (self.mask_w as i64, self.mask_h as i64);
        let row = y - my0;
        if row < 0 || row >= mh {
            return;
        }
        let (xa, xb) = ((xa - mx0).max(0), (xb - mx0).min(mw - 1));
        if xa > xb {
            return;
        }
        let cy = y as f64 + 0.5;
        let s = &mut *self.scratch;
        let line = &mut s.coverage[row as usize * mw as usize..(row + 1) as usize * mw as usize];
        for x in xa..=xb {
            let c = cov((x + mx0) as f64 + 0.5, cy) as f32;
            let m = &mut line[x as usize];
            if c > *m {
                *m = c;
            }
        }
        s.runs.push((row as usize, xa as usize, xb as usize + 1));
    }

    /// Adds the capsule of half-width `hw` about segment a–b (a stroke piece with round caps).
    ///
    /// With `opaque` (the colour of an opaque stroke) the pixels covered whole are painted
    /// at once instead of through the mask: blending that colour over itself changes nothing,
    /// so the image is the same.
    fn cover_capsule(&mut self, a: [f64; 2], b: [f64; 2], hw: f64, opaque: Option<[u8; 3]>) {
        let seg = Segment::new(a, b);
        let reach = hw + 0.5;
        // Closer than this to the segment, a pixel is covered whole.
        let inner = hw - 0.5;
        let y_lo = ceil_i64(a[1].min(b[1]) - reach - 0.5).max(self.mask_y0 as i64);
        let y_hi =
            floor_i64(a[1].max(b[1]) + reach - 0.5).min((self.mask_y0 + self.mask_h) as i64 - 1);
        let (mx0, mw) = (self.mask_x0 as i64, self.mask_w as i64);
        for y in y_lo..=y_hi {
            let cy = y as f64 + 0.5;
            let Some((x_lo, x_hi)) = seg.row(reach, cy) else {
                continue;
            };
            // Pixels of the mask's row, as mask columns.
            let xa = (ceil_i64(x_lo - 0.5) - mx0).max(0);
            let xb = (floor_i64(x_hi - 0.5) - mx0).min(mw - 1);
            if xa > xb {
                continue;
            }
            // The pixels covered whole, [ia, ib], need no distance.
            let (ia, ib) = match seg.row(inner, cy) {
                Some((l, h)) if inner > 0.0 => (
                    (ceil_i64(l - 0.5) - mx0).max(xa),
                    (floor_i64(h - 0.5) - mx0).min(xb),
                ),
                _ => (xb + 1, xb),
            };
            let row = (y - self.mask_y0 as i64) as usize;
            let s = &mut *self.scratch;
            if let (Some(px), true) = (opaque, ia <= ib) {
                let at = (y as usize * self.width + mx0 as usize) * 3;
                fill_rgb(
                    &mut self.rgb[at + ia as usize * 3..at + ib as usize * 3 + 3],
                    px,
                );
                let line = &mut s.coverage[row * mw as usize..(row + 1) * mw as usize];
                for x in (xa..ia).chain(ib + 1..=xb) {
                    let c = strip_coverage(seg.distance((x + mx0) as f64 + 0.5, cy), hw) as f32;
                    let m = &mut line[x as usize];
                    if c > *m {
                        *m = c;
                    }
                }
                s.runs.push((row, xa as usize, ia as usize));
                s.runs.push((row, ib as usize + 1, xb as usize + 1));
                continue;
            }
            let line = &mut s.coverage[row * mw as usize..(row + 1) * mw as usize];
            let mut raise = |x: i64, c: f32| {
                let m = &mut line[x as usize];
                if c > *m {
                    *m = c;
                }
            };
            let fringe = |x: i64| strip_coverage(seg.distance((x + mx0) as f64 + 0.5, cy), hw);
            if ia <= ib {
                for x in xa..ia {
                    raise(x, fringe(x) as f32);
                }
                for x in ia..=ib {
                    raise(x, 1.0);
                }
                for x in ib + 1..=xb {
                    raise(x, fringe(x) as f32);
                }
            } else {
                for x in xa..=xb {
                    raise(x, fringe(x) as f32);
                }
            }
            s.runs.push((row, xa as usize, xb as usize + 1));
        }
    }

    /// Adds the pixels of a ring about `c` at distance up to `reach` with coverage `cov(d)`,
    /// d the distance of a pixel's centre from `c`.
    fn cover_round(&mut self, c: [f64; 2], reach: f64, cov: impl Fn(f64) -> f64) {
        let y_lo = ceil_i64(c[1] - reach - 0.5).max(self.mask_y0 as i64);
        let y_hi = floor_i64(c[1] + reach - 0.5).min((self.mask_y0 + self.mask_h) as i64 - 1);
        for y in y_lo..=y_hi {
            let dy = y as f64 + 0.5 - c[1];
            let half = (reach * reach - dy * dy).max(0.0).sqrt();
            self.cover_row(
                y,
                ceil_i64(c[0] - half - 0.5),
                floor_i64(c[0] + half - 0.5),
                |x, y| cov((x - c[0]).hypot(y - c[1])),
            );
        }
    }

    /// Blends the mask in `color` at `opacity` and clears it.
    fn blend_mask(&mut self, color: Rgb, opacity: f64) {
        let alpha = opacity.clamp(0.0, 1.0) as f32 * 255.0;
        let s = &mut *self.scratch;
        let (mw, w) = (self.mask_w, self.width);
        let rgb = [color.0 as u32, color.1 as u32, color.2 as u32];
        for &(row, lo, hi) in &s.runs {
            let line = &mut s.coverage[row * mw + lo..row * mw + hi];
            let at = ((self.mask_y0 + row) * w + self.mask_x0 + lo) * 3;
            let dst = &mut self.rgb[at..at + (hi - lo) * 3];
            for (m, px) in line.iter_mut().zip(dst.chunks_exact_mut(3)) {
                if *m > 0.0 {
                    let a = (*m * alpha + 0.5) as u32;
                    *m = 0.0;
                    blend(px, rgb, a.min(255));
                }
            }
        }
    }

    /// Fills a polygon (nonzero for a simple one; anti-aliased) in `color` at `opacity`.
    pub(super) fn fill_polygon(&mut self, points: &[[f64; 2]], color: Rgb, opacity: f64) {
        if let Some((lo, hi)) = axis_aligned_rect(points) {
            return self.fill_rect(lo, hi, color, opacity);
        }
        // Clipped to the canvas widened by a pixel: the coverage inside is unchanged, and the
        // rasteriser's box stays small.
        let clipped = clip_to_box(
            points,
            [-1.0, -1.0],
            [self.width as f64 + 1.0, self.height as f64 + 1.0],
        );
        if clipped.len() < 3 {
            return;
        }
        let (lo, hi) = bounds(&clipped);
        if !self.start_mask(lo, hi) {
            return;
        }
        // The rasteriser's box: the polygon's with a column to spare on the right (the
        // accumulation writes one past the last covered pixel) and the mask inside it.
        let (bx0, by0) = (floor_i64(lo[0]), floor_i64(lo[1]));
        let bw = (ceil_i64(hi[0]) - bx0 + 2) as usize;
        let bh = (ceil_i64(hi[1]) - by0 + 1) as usize;
        let s = &mut *self.scratch;
        let r = s
            .polygon
            .get_or_insert_with(|| ab_glyph_rasterizer::Rasterizer::new(bw, bh));
        r.reset(bw, bh);
        let pt = |p: &[f64; 2]| {
            ab_glyph_rasterizer::point((p[0] - bx0 as f64) as f32, (p[1] - by0 as f64) as f32)
        };
        for k in 0..clipped.len() {
            r.draw_line(pt(&clipped[k]), pt(&clipped[(k + 1) % clipped.len()]));
        }
        let (mx0, my0, mw, mh) = (self.mask_x0, self.mask_y0, self.mask_w, self.mask_h);
        let (ox, oy) = ((mx0 as i64 - bx0) as usize, (my0 as i64 - by0) as usize);
        let cov = &mut s.coverage;
        let (mut x, mut y) = (0, 0);
        r.for_each_pixel(|_, a| {
            if x >= ox && y >= oy && x - ox < mw && y - oy < mh {
                cov[(y - oy) * mw + x - ox] = a.min(1.0);
            }
            x += 1;
            if x == bw {
                (x, y) = (0, y + 1);
            }
        });
        s.runs.extend((0..mh).map(|row| (row, 0, mw)));
        self.blend_mask(color, opacity);
    }

    /// Fills the rectangle [lo, hi]: a pixel is covered by its area inside (the product of
    /// its overlaps along x and y, as the polygon rasteriser would give).
    fn fill_rect(&mut self, lo: [f64; 2], hi: [f64; 2], color: Rgb, opacity: f64) {
        if !self.start_mask(lo, hi) {
            return;
        }
        let overlap = |p: usize, lo: f64, hi: f64| {
            ((p as f64 + 1.0).min(hi) - (p as f64).max(lo)).clamp(0.0, 1.0)
        };
        let (mx0, my0, mw, mh) = (self.mask_x0, self.mask_y0, self.mask_w, self.mask_h);
        let wx: Vec<f64> = (mx0..mx0 + mw).map(|x| overlap(x, lo[0], hi[0])).collect();
        let alpha = opacity.clamp(0.0, 1.0) * 255.0;
        let rgb = [color.0 as u32, color.1 as u32, color.2 as u32];
        // Columns inside whole: [full.0, full.1) of the mask.
        let full = (
            (ceil_i64(lo[0]) - mx0 as i64).clamp(0, mw as i64) as usize,
            (floor_i64(hi[0]) - mx0 as i64).clamp(0, mw as i64) as usize,
        );
        let solid = [color.0, color.1, color.2];
        for y in my0..my0 + mh {
            let wy = overlap(y, lo[1], hi[1]);
            let at = (y * self.width + mx0) * 3;
            let row = &mut self.rgb[at..at + mw * 3];
            if wy >= 1.0 && opacity >= 1.0 && full.0 < full.1 {
                // An opaque row: its inside filled, only the two ends blended.
                fill_rgb(&mut row[full.0 * 3..full.1 * 3], solid);
                for x in (0..full.0).chain(full.1..mw) {
                    let a = (wx[x] as f32 * alpha as f32 + 0.5) as u32;
                    blend(&mut row[x * 3..x * 3 + 3], rgb, a.min(255));
                }
                continue;
            }
            for (px, wx) in row.chunks_exact_mut(3).zip(&wx) {
                // As the mask's blend: coverage in f32, times the opacity in 1/255.
                let a = ((wx * wy) as f32 * alpha as f32 + 0.5) as u32;
                blend(px, rgb, a.min(255));
            }
        }
    }

    /// Strokes a polyline (closed: back to its first point) with round caps and joins.
    pub(super) fn stroke(
        &mut self,
        points: &[[f64; 2]],
        closed: bool,
        width: f64,
        dash: Option<f64>,
        color: Rgb,
        opacity: f64,
    ) {
        if points.is_empty() || width.is_nan() || width <= 0.0 {
            return;
        }
        let hw = 0.5 * width;
        let (lo, hi) = bounds(points);
        let reach = hw + 0.5;
        if !self.start_mask(
            [lo[0] - reach, lo[1] - reach],
            [hi[0] + reach, hi[1] + reach],
        ) {
            return;
        }
        let opaque = (opacity >= 1.0).then_some([color.0, color.1, color.2]);
        let mut path: Vec<[f64; 2]> = points.to_vec();
        if closed && points.len() > 2 {
            path.push(points[0]);
        }
        match dash {
            Some(d) if d >= MIN_DASH => {
                // Dashes near the mask's box; the ones beyond do not show.
                let lo = [self.mask_x0 as f64 - reach, self.mask_y0 as f64 - reach];
                let hi = [
                    (self.mask_x0 + self.mask_w) as f64 + reach,
                    (self.mask_y0 + self.mask_h) as f64 + reach,
                ];
                for piece in dashes(&path, d, lo, hi) {
                    self.cover_polyline(&piece, hw, opaque);
                }
            }
            _ => self.cover_polyline(&simplified(&path, SIMPLIFY_TOLERANCE), hw, opaque),
        }
        self.blend_mask(color, opacity);
    }

    fn cover_polyline(&mut self, path: &[[f64; 2]], hw: f64, opaque: Option<[u8; 3]>) {
        if path.len() == 1 {
            self.cover_capsule(path[0], path[0], hw, opaque);
        }
        for s in path.windows(2) {
            self.cover_capsule(s[0], s[1], hw, opaque);
        }
    }

    /// Fills a disc (anti-aliased).
    pub(super) fn fill_disc(&mut self, c: [f64; 2], r: f64, color: Rgb, opacity: f64) {
        let reach = r + 0.5;
        if r.is_nan()
            || r <= 0.0
            || !self.start_mask([c[0] - reach, c[1] - reach], [c[0] + reach, c[1] + reach])
        {
            return;
        }
        self.cover_round(c, reach, |d| edge_coverage(r - d));
        self.blend_mask(color, opacity);
    }

    /// Strokes a circle (anti-aliased).
    pub(super) fn stroke_circle(
        &mut self,
        c: [f64; 2],
        r: f64,
        width: f64,
        color: Rgb,
        opacity: f64,
    ) {
        let hw = 0.5 * width;
        let reach = r + hw + 0.5;
        if width.is_nan()
            || width <= 0.0
            || r.is_nan()
            || r < 0.0
            || !self.start_mask([c[0] - reach, c[1] - reach], [c[0] + reach, c[1] + reach])
        {
            return;
        }
        self.cover_round(c, reach, |d| strip_coverage((d - r).abs(), hw));
        self.blend_mask(color, opacity);
    }

    /// One line of text in the bundled font; `at` is on the baseline.
    pub(super) fn text(
        &mut self,
        at: [f64; 2],
        text: &str,
        size: f64,
        color: Rgb,
        anchor: Anchor,
        vertical: bool,
    ) {
        let f = font();
        let scale = px_scale(size);
        let scaled = f.as_scaled(scale);
        let width = text_width(text, size) as f32;
        let start = match anchor {
            Anchor::Start => 0.0,
            Anchor::Middle => -0.5 * width,
            Anchor::End => -width,
        };
        if !(at[0].abs() < FAR && at[1].abs() < FAR) {
            return;
        }
        let (w, h) = (self.width as i64, self.height as i64);
        let (ax, ay) = (at[0].round() as i64, at[1].round() as i64);
        let rgb = [color.0 as u32, color.1 as u32, color.2 as u32];
        let mut pen = start;
        let mut prev = None;
        for c in text.chars() {
            let id = f.glyph_id(c);
            if let Some(p) = prev {
                pen += scaled.kern(p, id);
            }
            // Glyphs are laid out about the anchor at the origin, then placed (and turned).
            let whole = pen.floor();
            let quarter = (((pen - whole) * 4.0).round() as u8).min(3);
            let g = glyph_bitmap(id, scale, quarter);
            pen += scaled.h_advance(id);
            prev = Some(id);
            if g.width == 0 {
                continue;
            }
            for (gy, row) in g.coverage.chunks_exact(g.width).enumerate() {
                for (gx, &cov) in row.iter().enumerate() {
                    if cov == 0 {
                        continue;
                    }
                    // (dx, dy): offset from the anchor in the text's own frame.
                    let dx = whole as i64 + g.origin.0 + gx as i64;
                    let dy = g.origin.1 + gy as i64;
                    let (px, py) = if vertical {
                        // Rotation by −90° (reading upwards): (dx, dy) -> (dy, −dx).
                        (ax + dy, ay - dx)
                    } else {
                        (ax + dx, ay + dy)
                    };
                    if px < 0 || py < 0 || px >= w || py >= h {
                        continue;
                    }
                    let i = ((py * w + px) * 3) as usize;
                    blend(&mut self.rgb[i..i + 3], rgb, cov as u32);
                }
            }
        }
    }
}

/// Fills RGB pixels with one colour, four pixels (three words) at a time.
#[inline]
fn fill_rgb(dst: &mut [u8], px: [u8; 3]) {
    let [r, g, b] = px;
    let words = [[r, g, b, r], [g, b, r, g], [b, r, g, b]];
    let mut chunks = dst.chunks_exact_mut(12);
    for c in &mut chunks {
        c[0..4].copy_from_slice(&words[0]);
        c[4..8].copy_from_slice(&words[1]);
        c[8..12].copy_from_slice(&words[2]);
    }
    for q in chunks.into_remainder().chunks_exact_mut(3) {
        q.copy_from_slice(&px);
    }
}

/// `dst` ← (c·a + dst·(255 − a) + 127) / 255 per channel, a in [0, 255].
#[inline]
fn blend(dst: &mut [u8], c: [u32; 3], a: u32) {
    if a == 0 {
        return;
    }
    if a >= 255 {
        dst.copy_from_slice(&[c[0] as u8, c[1] as u8, c[2] as u8]);
        return;
    }
    for (d, c) in dst.iter_mut().zip(c) {
        *d = ((c * a + *d as u32 * (255 - a) + 127) / 255) as u8;
    }
}

/// A stroke's segment a–b with what its capsules' rows and distances need.
struct Segment {
    a: [f64; 2],
    b: [f64; 2],
    /// |b − a|.
    len: f64,
    /// (b − a) / |b − a|, zero for a point.
    u: [f64; 2],
}

impl Segment {
    fn new(a: [f64; 2], b: [f64; 2]) -> Segment {
        let d = [b[0] - a[0], b[1] - a[1]];
        let len = d[0].hypot(d[1]);
        let u = if len > 0.0 {
            [d[0] / len, d[1] / len]
        } else {
            [0.0, 0.0]
        };
        Segment { a, b, len, u }
    }

    /// The distance from (x, y) to the segment.
    #[inline]
    fn distance(&self, x: f64, y: f64) -> f64 {
        let (px, py) = (x - self.a[0], y - self.a[1]);
        let t = (px * self.u[0] + py * self.u[1]).max(0.0).min(self.len);
        let (ex, ey) = (px - t * self.u[0], py - t * self.u[1]);
        (ex * ex + ey * ey).sqrt()
    }

    /// The x interval where the horizontal line at height `y` meets the capsule of radius `r`
    /// about the segment (convex, so the hull of where it meets the end discs and the middle
    /// rectangle).
    fn row(&self, r: f64, y: f64) -> Option<(f64, f64)> {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for p in [self.a, self.b] {
            let dy = y - p[1];
            if dy.abs() <= r {
                let half = (r * r - dy * dy).sqrt();
                lo = lo.min(p[0] - half);
                hi = hi.max(p[0] + half);
            }
        }
        if self.len > 0.0 {
            let [ux, uy] = self.u;
            // Along the segment t = (x − a.x)·ux + (y − a.y)·uy ∈ [0, len]; across it
            // s = −(x − a.x)·uy + (y − a.y)·ux ∈ [−r, r]: each an interval of x.
            let interval = |k: f64, m: f64, lo: f64, hi: f64| -> Option<(f64, f64)> {
                if k.abs() < 1e-12 {
                    (lo <= m && m <= hi).then_some((f64::NEG_INFINITY, f64::INFINITY))
                } else {
                    let (u, v) = ((lo - m) / k, (hi - m) / k);
                    Some((u.min(v), u.max(v)))
                }
            };
            let dy = y - self.a[1];
            let along = interval(ux, dy * uy, 0.0, self.len);
            let across = interval(-uy, dy * ux, -r, r);
            if let (Some(p), Some(q)) = (along, across) {
                let (l, h) = (p.0.max(q.0), p.1.min(q.1));
                if l <= h {
                    lo = lo.min(self.a[0] + l);
                    hi = hi.max(self.a[0] + h);
                }
            }
        }
        (lo <= hi).then_some((lo, hi))
    }
}

/// The corners (min, max) of `points` if they are the four corners of a rectangle with sides
/// along the axes, in either order around it.
fn axis_aligned_rect(points: &[[f64; 2]]) -> Option<([f64; 2], [f64; 2])> {
    if points.len() != 4 {
        return None;
    }
    let (lo, hi) = bounds(points);
    let corner =
        |p: &[f64; 2]| (p[0] == lo[0] || p[0] == hi[0]) && (p[1] == lo[1] || p[1] == hi[1]);
    // Consecutive corners share an x or a y: the sides are along the axes.
    let sides = (0..4).all(|k| {
        let (p, q) = (points[k], points[(k + 1) % 4]);
        (p[0] == q[0]) != (p[1] == q[1])
    });
    (points.iter().all(corner) && sides && lo[0] < hi[0] && lo[1] < hi[1]).then_some((lo, hi))
}

/// The bounding box of `points`: (min, max).
fn bounds(points: &[[f64; 2]]) -> ([f64; 2], [f64; 2]) {
    points.iter().fold(
        ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
        |(lo, hi), p| {
            (
                [lo[0].min(p[0]), lo[1].min(p[1])],
                [hi[0].max(p[0]), hi[1].max(p[1])],
            )
        },
    )
}

/// A polygon clipped to the box [lo, hi] (Sutherland–Hodgman; empty when the polygon has
/// a non-finite corner or misses the box).
fn clip_to_box(points: &[[f64; 2]], lo: [f64; 2], hi: [f64; 2]) -> Vec<[f64; 2]> {
    if !points.iter().all(|p| p[0].is_finite() && p[1].is_finite()) {
        return Vec::new();
    }
    let mut poly = points.to_vec();
    // Each side as (axis, bound, keep the side below the bound).
    for (axis, bound, below) in [
        (0, lo[0], false),
        (0, hi[0], true),
        (1, lo[1], false),
        (1, hi[1], true),
    ] {
        let inside = |p: &[f64; 2]| {
            if below {
                p[axis] <= bound
            } else {
                p[axis] >= bound
            }
        };
        let mut out = Vec::with_capacity(poly.len() + 4);
        for k in 0..poly.len() {
            let (p, q) = (poly[k], poly[(k + 1) % poly.len()]);
            let (ip, iq) = (inside(&p), inside(&q));
            if ip {
                out.push(p);
            }
            if ip != iq {
                let t = (bound - p[axis]) / (q[axis] - p[axis]);
                let mut x = [p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])];
                x[axis] = bound;
                out.push(x);
            }
        }
        poly = out;
        if poly.is_empty() {
            break;
        }
    }
    poly
}

/// How far \[px\] a solid stroke's centre line may move when points in a nearly straight run
/// are dropped: a twentieth of a pixel changes no edge pixel by more than 5 % coverage. A
/// curve sampled every pixel or two (σ along a trajectory) keeps a fraction of its points.
const SIMPLIFY_TOLERANCE: f64 = 0.05;

/// Longest run of points replaced by one segment (bounds the work per kept point).
const SIMPLIFY_RUN: usize = 64;

/// `path` without the points that lie within `tolerance` of the segment replacing their run
/// (greedy from the first point; the first and last points are kept).
fn simplified(path: &[[f64; 2]], tolerance: f64) -> Vec<[f64; 2]> {
    if path.len() < 3 {
        return path.to_vec();
    }
    let mut out = vec![path[0]];
    let mut start = 0;
    for end in 2..path.len() {
        let seg = Segment::new(path[start], path[end]);
        let straight = end - start <= SIMPLIFY_RUN
            && path[start + 1..end]
                .iter()
                .all(|p| seg.distance(p[0], p[1]) <= tolerance);
        if !straight {
            start = end - 1;
            out.push(path[start]);
        }
    }
    out.push(path[path.len() - 1]);
    out
}

/// The shortest dash \[px\] drawn as dashes; shorter ones would not show as dashes, and the
/// stroke is drawn solid.
const MIN_DASH: f64 = 0.25;

/// The most dash periods along the diagonal of a stroke's box; beyond, the stroke is drawn
/// solid (only a stroke much wider than the canvas has such a box).
const MAX_DASHES: f64 = 1e5;

/// The part of segment a–b (of length `len`) inside the box [lo, hi], as arc lengths from a
/// (Liang–Barsky clipping); `None` when it misses the box.
fn clip_segment(
    a: [f64; 2],
    b: [f64; 2],
    len: f64,
    lo: [f64; 2],
    hi: [f64; 2],
) -> Option<(f64, f64)> {
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for k in 0..2 {
        let d = b[k] - a[k];
        if d == 0.0 {
            if a[k] < lo[k] || a[k] > hi[k] {
                return None;
            }
            continue;
        }
        let (u, v) = ((lo[k] - a[k]) / d, (hi[k] - a[k]) / d);
        t0 = t0.max(u.min(v));
        t1 = t1.min(u.max(v));
    }
    (t0 <= t1).then_some((t0 * len, t1 * len))
}

/// The dashes of a polyline near the box [lo, hi]: pieces of arc length `d` every `2d`
/// from its first point (dashes far from the box are only counted, so a long path costs no
/// more than its visible part). A non-finite point breaks the path, which starts again, on,
/// after it. A box longer than [`MAX_DASHES`] periods gives the whole path as one piece.
fn dashes(path: &[[f64; 2]], d: f64, lo: [f64; 2], hi: [f64; 2]) -> Vec<Vec<[f64; 2]>> {
    let period = 2.0 * d;
    if (hi[0] - lo[0]).hypot(hi[1] - lo[1]) > MAX_DASHES * period {
        // A stroke far wider than the canvas: one blob, dashed or not.
        return vec![path.to_vec()];
    }
    let mut pieces = Vec::new();
    let mut current: Vec<[f64; 2]> = Vec::new();
    let flush = |current: &mut Vec<[f64; 2]>, pieces: &mut Vec<Vec<[f64; 2]>>| {
        if current.len() > 1 {
            pieces.push(std::mem::take(current));
        }
        current.clear();
    };
    // Arc length into the current period [0, 2d): on while below d.
    let mut phase = 0.0;
    for s in path.windows(2) {
        let (a, b) = (s[0], s[1]);
        let len = (b[0] - a[0]).hypot(b[1] - a[1]);
        if !len.is_finite() {
            flush(&mut current, &mut pieces);
            phase = 0.0;
            continue;
        }
        let Some((u0, u1)) = clip_segment(a, b, len, lo, hi) else {
            flush(&mut current, &mut pieces);
            phase = (phase + len) % period;
            continue;
        };
        if u0 > 0.0 {
            flush(&mut current, &mut pieces);
            phase = (phase + u0) % period;
        }
        let at = |u: f64| {
            let t = if len > 0.0 { u / len } else { 0.0 };
            [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])]
        };
        if phase < d && current.is_empty() {
            current.push(at(u0));
        }
        // Stepped from the clipped start, so that the steps stay exact far from a.
        let span = u1 - u0;
        let mut v = 0.0;
        while v < span {
            let on = phase < d;
            let step = (if on { d - phase } else { period - phase }).min(span - v);
            if step <= 0.0 {
                break;
            }
            v += step;
            phase += step;
            if on {
                current.push(at(u0 + v));
                if phase >= d {
                    flush(&mut current, &mut pieces);
                }
            } else if phase >= period {
                phase = 0.0;
                current.push(at(u0 + v));
            }
        }
        if u1 < len {
            flush(&mut current, &mut pieces);
            phase = (phase + (len - u1)) % period;
        }
    }
    flush(&mut current, &mut pieces);
    pieces
}

/// A rasterised glyph: coverage in [0, 255] over a box at `origin` (pixels, from the pen
/// position's integer part).
struct GlyphBitmap {
    origin: (i64, i64),
    width: usize,
    coverage: Vec<u8>,
}

/// Glyph bitmaps by (glyph, size bits, pen fraction in quarters of a pixel), packed in one
/// word: labels repeat the same few glyphs, and outlining them is most of the cost of text.
/// The bitmap of a key is always the same, so the caches change no pixel. Each thread looks
/// in its own cache first (no lock per glyph), then in the shared one (a glyph is outlined
/// once per process).
type GlyphCache = HashMap<u64, Arc<GlyphBitmap>, BuildHasherDefault<KeyHasher>>;

/// A hasher for the glyph caches' packed keys (one multiply; the keys are not adversarial).
#[derive(Default)]
struct KeyHasher(u64);

impl Hasher for KeyHasher {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.write_u64(b as u64);
        }
    }

    fn write_u64(&mut self, v: u64) {
        self.0 = (self.0.rotate_left(5) ^ v).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    }
}

fn glyph_bitmap(id: ab_glyph::GlyphId, scale: PxScale, quarter: u8) -> Arc<GlyphBitmap> {
    thread_local! {
        static LOCAL: RefCell<GlyphCache> = RefCell::new(GlyphCache::default());
    }
    static SHARED: OnceLock<Mutex<GlyphCache>> = OnceLock::new();
    let key = ((id.0 as u64) << 40) | ((scale.y.to_bits() as u64) << 8) | quarter as u64;
    if let Some(g) = LOCAL.with(|c| c.borrow().get(&key).cloned()) {
        return g;
    }
    let shared = SHARED.get_or_init(|| Mutex::new(GlyphCache::default()));
    let found = shared
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .get(&key)
        .cloned();
    let bitmap = found.unwrap_or_else(|| {
        let bitmap = Arc::new(outline_glyph(id, scale, quarter));
        shared
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .insert(key, bitmap.clone());
        bitmap
    });
    LOCAL.with(|c| c.borrow_mut().insert(key, bitmap.clone()));
    bitmap
}

/// The coverage bitmap of a glyph at `scale`, its pen `quarter` quarters of a pixel right of
/// a whole pixel.
fn outline_glyph(id: ab_glyph::GlyphId, scale: PxScale, quarter: u8) -> GlyphBitmap {
    let glyph = id.with_scale_and_position(scale, ab_glyph::point(quarter as f32 * 0.25, 0.0));
    match font().outline_glyph(glyph) {
        Some(outlined) => {
            let b = outlined.px_bounds();
            let (width, height) = (b.width() as usize, b.height() as usize);
            let mut coverage = vec![0u8; width * height];
            outlined.draw(|gx, gy, cov| {
                let i = gy as usize * width + gx as usize;
                if i < coverage.len() {
                    coverage[i] = (cov.clamp(0.0, 1.0) * 255.0).round() as u8;
                }
            });
            GlyphBitmap {
                origin: (b.min.x as i64, b.min.y as i64),
                width,
                coverage,
            }
        }
        None => GlyphBitmap {
            origin: (0, 0),
            width: 0,
            coverage: Vec::new(),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::super::{Canvas, Fill, Shape, Stroke};
    use super::*;

    fn pixel(rgb: &[u8], width: usize, x: usize, y: usize) -> [u8; 3] {
        let i = (y * width + x) * 3;
        [rgb[i], rgb[i + 1], rgb[i + 2]]
    }

    #[test]
    fn a_translucent_polyline_crossing_itself_is_blended_once() {
        let mut c = Canvas::new(40, 40);
        c.push(Shape::Polyline {
            points: vec![
                [5.0, 20.0],
                [35.0, 20.0],
                [35.0, 35.0],
                [20.0, 35.0],
                [20.0, 5.0],
            ],
            stroke: Stroke {
                color: Rgb(0, 0, 0),
                width: 4.0,
                opacity: 0.5,
                dash: None,
            },
        });
        let rgb = c.to_rgb();
        // The crossing (20, 20) and a plain stretch (10, 20): both half grey (a = 128 of 255).
        assert_eq!(pixel(&rgb, 40, 20, 20), [127, 127, 127]);
        assert_eq!(pixel(&rgb, 40, 10, 20), [127, 127, 127]);
        assert_eq!(pixel(&rgb, 40, 10, 10), [255, 255, 255]);
    }

    #[test]
    fn a_line_on_pixel_edges_covers_its_rows_whole_and_a_hairline_by_its_width() {
        let mut c = Canvas::new(30, 20);
        // 2 px wide about y = 10: rows 9 and 10 whole, 8 and 11 untouched.
        c.line([2.0, 10.0], [28.0, 10.0], Stroke::solid(Rgb(0, 0, 0), 2.0));
        // 0.5 px wide about y = 15.5 (a pixel row's centre): row 15 at half coverage.
        c.line([2.0, 15.5], [28.0, 15.5], Stroke::solid(Rgb(0, 0, 0), 0.5));
        let rgb = c.to_rgb();
        assert_eq!(pixel(&rgb, 30, 15, 9), [0, 0, 0]);
        assert_eq!(pixel(&rgb, 30, 15, 10), [0, 0, 0]);
        assert_eq!(pixel(&rgb, 30, 15, 8), [255, 255, 255]);
        assert_eq!(pixel(&rgb, 30, 15, 11), [255, 255, 255]);
        assert_eq!(pixel(&rgb, 30, 15, 15), [127, 127, 127]);
    }

    #[test]
    fn a_disc_covers_its_area() {
        let r = 9.3;
        let mut c = Canvas::new(30, 30);
        c.push(Shape::Circle {
            center: [15.2, 14.7],
            radius: r,
            fill: Some(Fill::solid(Rgb(0, 0, 0))),
            stroke: None,
        });
        let rgb = c.to_rgb();
        let area: f64 = rgb
            .chunks_exact(3)
            .map(|p| (255 - p[0] as u32) as f64 / 255.0)
            .sum();
        let exact = std::f64::consts::PI * r * r;
        assert!((area - exact).abs() < 0.01 * exact, "{area} vs {exact}");
    }

    #[test]
    fn a_polygon_off_the_canvas_is_clipped_with_its_inside_exact() {
        let mut c = Canvas::new(20, 20);
        // A diamond reaching far beyond the left and top edges.
        c.push(Shape::Polygon {
            points: vec![[-500.0, 10.0], [10.0, -500.0], [520.0, 10.0], [10.0, 16.0]],
            fill: Some(Fill::solid(Rgb(0, 0, 255))),
            stroke: None,
        });
        let rgb = c.to_rgb();
        assert_eq!(pixel(&rgb, 20, 0, 0), [0, 0, 255]);
        assert_eq!(pixel(&rgb, 20, 10, 12), [0, 0, 255]);
        assert_eq!(pixel(&rgb, 20, 10, 18), [255, 255, 255]);
    }

    #[test]
    fn dashes_are_on_for_half_the_arc_length_across_corners() {
        let path = [[0.0, 0.0], [10.0, 0.0], [10.0, 7.0]];
        let pieces = dashes(&path, 3.0, [-1.0, -1.0], [100.0, 100.0]);
        let on: f64 = pieces
            .iter()
            .flat_map(|p| p.windows(2))
            .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
            .sum();
        // 17 = 2 × 6 + 5: on 3 + 3, then 3 of the last 5.
        assert!((on - 9.0).abs() < 1e-12, "{on}");
        // The second dash [6, 9] and the third [12, 15] (around the corner at 10).
        assert_eq!(pieces.len(), 3);
        assert_eq!(pieces[2], vec![[10.0, 2.0], [10.0, 5.0]]);
    }

    #[test]
    fn dashes_of_a_path_from_far_away_keep_their_phase_in_the_box() {
        let path = [[-1e6, 5.0], [1e6, 5.0]];
        let pieces = dashes(&path, 3.0, [0.0, 0.0], [100.0, 10.0]);
        // On where (x + 10⁶) mod 6 < 3: 17 dashes start in [0, 100], one is cut at 0.
        assert_eq!(pieces.len(), 17);
        for p in &pieces {
            let (x0, x1) = (p[0][0], p[p.len() - 1][0]);
            assert!((0.0..=100.0).contains(&x0) && (0.0..=100.0).contains(&x1));
            let start = (x0 + 1e6).rem_euclid(6.0);
            assert!(x0 == 0.0 || start.min(6.0 - start) < 1e-6, "{x0}");
        }
    }

    #[test]
    fn a_polyline_keeps_its_corners_and_drops_points_on_straight_runs() {
        let path: Vec<[f64; 2]> = (0..=20)
            .map(|k| [k as f64, 0.01 * (k % 2) as f64])
            .chain((1..=10).map(|k| [20.0, k as f64]))
            .collect();
        let s = simplified(&path, SIMPLIFY_TOLERANCE);
        assert_eq!(s, vec![[0.0, 0.0], [20.0, 0.0], [20.0, 10.0]]);
        // Every dropped point is within the tolerance of the kept polyline.
        for p in &path {
            let d = s
                .windows(2)
                .map(|w| Segment::new(w[0], w[1]).distance(p[0], p[1]))
                .fold(f64::INFINITY, f64::min);
            assert!(d <= SIMPLIFY_TOLERANCE, "{p:?} at {d}");
        }
        // A zigzag of a pixel keeps every point.
        let zigzag: Vec<[f64; 2]> = (0..10).map(|k| [k as f64, (k % 2) as f64]).collect();
        assert_eq!(simplified(&zigzag, SIMPLIFY_TOLERANCE), zigzag);
    }

    /// Shapes anywhere (far off the canvas, NaN, infinite, negative sizes) are drawn or
    /// skipped, never a panic; the image keeps its size.
    #[test]
    fn shapes_with_wild_coordinates_never_panic() {
        // A fixed linear congruential sequence: the same shapes on every run.
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            let u = (state >> 11) as f64 / (1u64 << 53) as f64;
            match state % 16 {
                0 => f64::NAN,
                1 => f64::INFINITY,
                2 => -1e12,
                3 => 1e12,
                4 => -3.0,
                5 => 0.0,
                _ => u * 90.0 - 20.0,
            }
        };
        for _ in 0..2000 {
            let mut c = Canvas::new(50, 40);
            let p = |n: &mut dyn FnMut() -> f64| [n(), n()];
            c.push(Shape::Facet {
                points: [p(&mut next), p(&mut next), p(&mut next)],
                color: Rgb(1, 2, 3),
            });
            c.push(Shape::Polygon {
                points: (0..5).map(|_| p(&mut next)).collect(),
                fill: Some(Fill {
                    color: Rgb(9, 8, 7),
                    opacity: next(),
                }),
                stroke: Some(Stroke {
                    color: Rgb(4, 5, 6),
                    width: next(),
                    opacity: 0.5,
                    dash: Some(next()),
                }),
            });
            c.push(Shape::Polyline {
                points: (0..4).map(|_| p(&mut next)).collect(),
                stroke: Stroke::solid(Rgb(0, 0, 0), next()),
            });
            c.push(Shape::Circle {
                center: p(&mut next),
                radius: next(),
                fill: Some(Fill::solid(Rgb(10, 20, 30))),
                stroke: Some(Stroke::solid(Rgb(0, 0, 0), next())),
            });
            c.push(Shape::Text {
                at: p(&mut next),
                text: "Q σ".into(),
                size: 12.0,
                color: Rgb(0, 0, 0),
                anchor: Anchor::Middle,
                vertical: next() > 10.0,
            });
            assert_eq!(c.to_rgb().len(), 50 * 40 * 3);
        }
    }

    #[test]
    fn axis_aligned_rectangles_are_recognised_in_either_order() {
        let r = [[1.0, 2.0], [4.0, 2.0], [4.0, 6.0], [1.0, 6.0]];
        assert_eq!(axis_aligned_rect(&r), Some(([1.0, 2.0], [4.0, 6.0])));
        let mut rev = r;
        rev.reverse();
        assert!(axis_aligned_rect(&rev).is_some());
        // A bow tie through the same corners is not a rectangle.
        assert!(axis_aligned_rect(&[r[0], r[2], r[1], r[3]]).is_none());
    }
}
