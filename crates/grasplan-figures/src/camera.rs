//! An orthographic camera (as the paper's figures): object-frame points to image pixels,
//! shared by the SVG and the PNG of a picture.

use nalgebra::Vector3;

/// An orthographic camera looking at the object frame from direction `toward`.
///
/// A point p maps to pixel `(offset_x + scale · (p − center)·right, offset_y − scale ·
/// (p − center)·up)` (x right, y down) and to depth `(p − center)·toward` (larger is nearer
/// the viewer). `(right, up, toward)` is a right-handed orthonormal frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Image x axis, in the object frame (unit).
    pub right: Vector3<f64>,
    /// Image up axis, in the object frame (unit).
    pub up: Vector3<f64>,
    /// From the scene to the viewer, in the object frame (unit).
    pub toward: Vector3<f64>,
    /// The object-frame point drawn at pixel (`offset_x`, `offset_y`).
    pub center: Vector3<f64>,
    /// Pixels per length unit.
    pub scale: f64,
    /// Pixel x of `center`.
    pub offset_x: f64,
    /// Pixel y of `center`.
    pub offset_y: f64,
}

impl Camera {
    /// A camera looking from azimuth `azimuth` (about the object's +z, from +x) and elevation
    /// `elevation` (above the xy plane) \[rad\], with +z drawn upwards, centred on the origin
    /// at one pixel per unit. Use [`Camera::fit`] to frame points.
    pub fn from_angles(azimuth: f64, elevation: f64) -> Camera {
        let (sa, ca) = azimuth.sin_cos();
        let (se, ce) = elevation.sin_cos();
        let toward = Vector3::new(ce * ca, ce * sa, se);
        let right = Vector3::new(-sa, ca, 0.0);
        let up = toward.cross(&right);
        Camera {
            right,
            up,
            toward,
            center: Vector3::zeros(),
            scale: 1.0,
            offset_x: 0.0,
            offset_y: 0.0,
        }
    }

    /// The camera scaled and shifted so that every point of `points` lies inside the pixel box
    /// `[x0, x0 + w] × [y0, y0 + h]`, centred, as large as possible.
    pub fn fit(mut self, points: &[[f64; 3]], x0: f64, y0: f64, w: f64, h: f64) -> Camera {
        let (mut lo_x, mut hi_x, mut lo_y, mut hi_y) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for p in points {
            let v = Vector3::from(*p);
            let (x, y) = (v.dot(&self.right), v.dot(&self.up));
            lo_x = lo_x.min(x);
            hi_x = hi_x.max(x);
            lo_y = lo_y.min(y);
            hi_y = hi_y.max(y);
        }
        if points.is_empty() {
            (lo_x, hi_x, lo_y, hi_y) = (-1.0, 1.0, -1.0, 1.0);
        }
        let span_x = (hi_x - lo_x).max(1e-12);
        let span_y = (hi_y - lo_y).max(1e-12);
        self.scale = (w / span_x).min(h / span_y);
        let (mx, my) = (0.5 * (lo_x + hi_x), 0.5 * (lo_y + hi_y));
        self.center = self.right * mx + self.up * my;
        self.offset_x = x0 + 0.5 * w;
        self.offset_y = y0 + 0.5 * h;
        self
    }

    /// Pixel (x, y) and depth of an object-frame point.
    pub fn project(&self, p: &[f64; 3]) -> [f64; 3] {
        let d = Vector3::from(*p) - self.center;
        [
            self.offset_x + self.scale * d.dot(&self.right),
            self.offset_y - self.scale * d.dot(&self.up),
            d.dot(&self.toward),
        ]
    }

    /// The pixel direction (x right, y down) of an object-frame direction, per unit length.
    pub fn project_direction(&self, v: &Vector3<f64>) -> [f64; 2] {
        [v.dot(&self.right), -v.dot(&self.up)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn the_frame_is_right_handed_and_orthonormal() {
        for &(a, e) in &[(0.3, 0.2), (2.0, -0.7), (-1.0, 1.2)] {
            let c = Camera::from_angles(a, e);
            assert!((c.right.cross(&c.up) - c.toward).norm() < 1e-12);
            assert!((c.up.norm() - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn looking_from_plus_x_draws_y_to_the_right_and_z_up() {
        let c = Camera::from_angles(0.0, 0.0);
        let p = c.project(&[5.0, 2.0, 3.0]);
        assert!((p[0] - 2.0).abs() < 1e-12 && (p[1] + 3.0).abs() < 1e-12);
        assert!((p[2] - 5.0).abs() < 1e-12);
        let top = Camera::from_angles(0.0, FRAC_PI_2);
        assert!((top.project(&[0.0, 0.0, 1.0])[2] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn fit_puts_the_points_inside_the_box_touching_it() {
        let pts = [[0.0, -1.0, 0.0], [0.0, 3.0, 2.0], [1.0, 1.0, -2.0]];
        let c = Camera::from_angles(0.0, 0.0).fit(&pts, 10.0, 20.0, 100.0, 50.0);
        let (mut lo, mut hi) = ([f64::MAX; 2], [f64::MIN; 2]);
        for p in &pts {
            let q = c.project(p);
            for k in 0..2 {
                lo[k] = lo[k].min(q[k]);
                hi[k] = hi[k].max(q[k]);
            }
        }
        assert!(lo[0] >= 10.0 - 1e-9 && hi[0] <= 110.0 + 1e-9);
        assert!(lo[1] >= 20.0 - 1e-9 && hi[1] <= 70.0 + 1e-9);
        // Height 4 in a box 50 px high: 12.5 px per unit; x span 4 would allow 25.
        assert!((c.scale - 12.5).abs() < 1e-12);
    }
}
