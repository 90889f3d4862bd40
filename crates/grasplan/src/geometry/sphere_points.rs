//! Evenly spread unit directions: the Fibonacci (golden-spiral) lattice on the sphere.

use super::Vector3;

/// Direction `k` of the `n`-point Fibonacci lattice: z_k = 1 − (2k + 1)/n,
/// u_k = (r cos a_k, r sin a_k, z_k) with r = √(1 − z_k²) and a_k = k π (3 − √5).
/// Used by the approach placements, the paper's support formula (as a start lattice) and
/// the figures' tessellation, so all three sample the same points.
pub fn fibonacci_direction(k: usize, n: usize) -> Vector3 {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let z = 1.0 - (2.0 * k as f64 + 1.0) / n as f64;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let (s, c) = (golden * k as f64).sin_cos();
    Vector3::new(r * c, r * s, z)
}

/// The whole `n`-point lattice, in index order.
pub fn fibonacci_directions(n: usize) -> Vec<Vector3> {
    (0..n).map(|k| fibonacci_direction(k, n)).collect()
}
