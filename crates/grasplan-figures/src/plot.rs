//! Plot helpers shared by the σ and Q plots: nice tick values, a framed axes box mapping data
//! to pixels, and the colour map.

use crate::canvas::{Anchor, Canvas, Fill, Rgb, Stroke};
use crate::model::short_number;

/// Text colour of the plots.
pub const TEXT: Rgb = Rgb(25, 25, 25);
const GRID: Rgb = Rgb(225, 225, 225);

/// About `count` round tick values covering [lo, hi] (1, 2 or 5 times a power of ten apart).
pub fn ticks(lo: f64, hi: f64, count: usize) -> Vec<f64> {
    if !(lo.is_finite() && hi.is_finite()) || hi <= lo {
        return vec![lo];
    }
    let raw = (hi - lo) / count.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// A plot box: data ranges mapped to a pixel rectangle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axes {
    /// Left edge \[px\].
    pub x0: f64,
    /// Top edge \[px\].
    pub y0: f64,
    /// Width \[px\].
    pub w: f64,
    /// Height \[px\].
    pub h: f64,
    /// Data range along x.
    pub x_range: (f64, f64),
    /// Data range along y.
    pub y_range: (f64, f64),
}

impl Axes {
    /// Pixel x of data x.
    pub fn px(&self, x: f64) -> f64 {
        let (a, b) = self.x_range;
        self.x0 + (x - a) / (b - a) * self.w
    }

    /// Pixel y of data y.
    pub fn py(&self, y: f64) -> f64 {
        let (a, b) = self.y_range;
        self.y0 + self.h - (y - a) / (b - a) * self.h
    }

    /// The frame, grid lines, tick labels and axis labels.
    pub fn draw(&self, c: &mut Canvas, x_label: &str, y_label: &str, x_ticks: &[f64]) {
        c.rect(
            self.x0,
            self.y0,
            self.w,
            self.h,
            Some(Fill::solid(Rgb(255, 255, 255))),
            None,
        );
        for &t in &ticks(self.y_range.0, self.y_range.1, 6) {
            let y = self.py(t);
            c.line(
                [self.x0, y],
                [self.x0 + self.w, y],
                Stroke::solid(GRID, 1.0),
            );
            c.text(
                [self.x0 - 6.0, y + 4.0],
                short_number(t, 3),
                12.0,
                TEXT,
                Anchor::End,
            );
        }
        for &t in x_ticks {
            let x = self.px(t);
            c.line(
                [x, self.y0],
                [x, self.y0 + self.h],
                Stroke::solid(GRID, 1.0),
            );
            c.text(
                [x, self.y0 + self.h + 16.0],
                short_number(t, 3),
                12.0,
                TEXT,
                Anchor::Middle,
            );
        }
        c.rect(
            self.x0,
            self.y0,
            self.w,
            self.h,
            None,
            Some(Stroke::solid(Rgb(90, 90, 90), 1.0)),
        );
        c.text(
            [self.x0 + 0.5 * self.w, self.y0 + self.h + 36.0],
            x_label,
            13.0,
            TEXT,
            Anchor::Middle,
        );
        c.push(crate::canvas::Shape::Text {
            at: [self.x0 - 44.0, self.y0 + 0.5 * self.h],
            text: y_label.to_string(),
            size: 13.0,
            color: TEXT,
            anchor: Anchor::Middle,
            vertical: true,
        });
    }
}

/// The viridis colour map at t ∈ [0, 1] (interpolated between 9 of its colours).
pub fn viridis(t: f64) -> Rgb {
    const STOPS: [Rgb; 9] = [
        Rgb(68, 1, 84),
        Rgb(71, 45, 123),
        Rgb(59, 82, 139),
        Rgb(44, 114, 142),
        Rgb(33, 145, 140),
        Rgb(40, 174, 128),
        Rgb(94, 201, 98),
        Rgb(173, 220, 48),
        Rgb(253, 231, 37),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (STOPS.len() - 1) as f64;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    STOPS[i].mix(STOPS[i + 1], x - i as f64)
}

/// Colours of the series of a plot, in order (cycled).
pub const SERIES: [Rgb; 6] = [
    Rgb(31, 119, 180),
    Rgb(255, 127, 14),
    Rgb(44, 160, 44),
    Rgb(148, 103, 189),
    Rgb(140, 86, 75),
    Rgb(227, 119, 194),
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_and_inside_the_range() {
        assert_eq!(ticks(0.0, 5.0, 5), vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0]);
        let t = ticks(0.37, 1.12, 6);
        assert!(t.iter().all(|v| (0.37..=1.12).contains(v)));
        assert!((t[1] - t[0] - 0.1).abs() < 1e-12 || (t[1] - t[0] - 0.2).abs() < 1e-12);
    }

    #[test]
    fn axes_map_the_corners_of_the_ranges_to_the_box() {
        let a = Axes {
            x0: 10.0,
            y0: 20.0,
            w: 100.0,
            h: 50.0,
            x_range: (0.0, 5.0),
            y_range: (1.0, 2.0),
        };
        assert!((a.px(0.0) - 10.0).abs() < 1e-12 && (a.px(5.0) - 110.0).abs() < 1e-12);
        assert!((a.py(1.0) - 70.0).abs() < 1e-12 && (a.py(2.0) - 20.0).abs() < 1e-12);
    }
}
