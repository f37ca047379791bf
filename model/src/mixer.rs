//! Eq. (2): the rotor thrusts F1..F4 to the wrench (U_T, U_phi, U_theta, U_psi), and its inverse.
//!   U_T = F1 + F2 + F3 + F4, U_phi = L (F4 - F2), U_theta = L (F3 - F1),
//!   U_psi = (d/b) (F1 - F2 + F3 - F4).

use nalgebra::{Matrix4, Vector4};

use crate::{k, Real, Vehicle};

/// Eq. (2) as a matrix E (wrench = E F).
pub fn e_matrix(l: f64, d_over_b: f64) -> Matrix4<f64> {
    #[rustfmt::skip]
    let e = Matrix4::new(
        1.0, 1.0, 1.0, 1.0,
        0.0, -l, 0.0, l,
        -l, 0.0, l, 0.0,
        d_over_b, -d_over_b, d_over_b, -d_over_b,
    );
    e
}

/// Eq. (2) applied: the wrench of the thrusts `f`.
pub fn wrench<T: Real>(v: &Vehicle, f: &Vector4<T>) -> Vector4<T> {
    let (l, d_b) = (k::<T>(v.l), k::<T>(v.d_over_b()));
    Vector4::new(f.sum(), l * (f[3] - f[1]), l * (f[2] - f[0]), d_b * (f[0] - f[1] + f[2] - f[3]))
}

/// The inverse of eq. (2), E^-1 (None if the vehicle's L or d/b make E singular).
pub fn e_inverse(v: &Vehicle) -> Option<Matrix4<f64>> {
    e_matrix(v.l, v.d_over_b()).try_inverse()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matrix_function_and_inverse_agree() {
        let v = Vehicle::default();
        let f = Vector4::new(1.2, 1.7, 1.4, 1.9);
        let e = e_matrix(v.l, v.d_over_b());
        assert!((e * f - wrench(&v, &f)).norm() < 1e-15);
        assert!((e_inverse(&v).unwrap() * wrench(&v, &f) - f).norm() < 1e-12);
        assert!(e_inverse(&Vehicle { l: 0.0, ..v }).is_none());
    }
}
