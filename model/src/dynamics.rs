//! The known terms of the angular equations of eq. (1): gyroscopic coupling, the rotors'
//! gyroscopic term J_m Omega and the rotational drag, divided by the inertias. The plant
//! integrates them (its paper model); the controller's observer (delta of eq. 4) and attitude
//! control (xi of eq. 46) compensate them. Beside them the rigid body's equations of motion (in
//! still air, or in a wind with the drag of [`crate::aero`]) and the RK4 step: the plant
//! integrates them, and the controller's planned transition (control::plan) predicts with the
//! same ones.

use nalgebra::{Quaternion, SVector, UnitQuaternion, Vector3, Vector4};

use crate::aero::Aero;
use crate::{k, Real, Vehicle};

/// The angular rows of eq. (1): (phi'', theta'', psi'') under the torques `tau` with Euler
/// rates `de` and the residual rotor speed `omega` (signs as restored in docs/equations.md).
pub fn angular_accelerations(v: &Vehicle, de: &Vector3<f64>, omega: f64, tau: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(
        (tau[0] + (v.iy - v.iz) * de[1] * de[2] - v.j_m * de[1] * omega - v.k_rot[0] * de[0]) / v.ix,
        (tau[1] + (v.iz - v.ix) * de[0] * de[2] + v.j_m * de[0] * omega - v.k_rot[1] * de[1]) / v.iy,
        (tau[2] + (v.ix - v.iy) * de[0] * de[1] - v.k_rot[2] * de[2]) / v.iz,
    )
}

/// The known part of the angular accelerations (no torque): xi of eq. (46) and the angular rows
/// of the observer's delta.
pub fn known_accelerations(v: &Vehicle, de: &Vector3<f64>, omega: f64) -> Vector3<f64> {
    angular_accelerations(v, de, omega, &Vector3::zeros())
}

/// The translational drag of eq. (1) as an acceleration, -K v / m.
pub fn drag_acceleration<T: Real>(v: &Vehicle, vel: &Vector3<T>) -> Vector3<T> {
    -vel.component_mul(&v.k_tr.cast::<T>()) / k::<T>(v.m)
}

/// One classical Runge-Kutta step of length `h` of x' = f(x) (the plant's integrator, and the
/// controller's prediction of it).
pub fn rk4<const N: usize>(
    f: impl Fn(&SVector<f64, N>) -> SVector<f64, N>,
    x: &SVector<f64, N>,
    h: f64,
) -> SVector<f64, N> {
    let k1 = f(x);
    let k2 = f(&(x + k1 * (h / 2.0)));
    let k3 = f(&(x + k2 * (h / 2.0)));
    let k4 = f(&(x + k3 * h));
    x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
}

/// Rigid body: world-frame translation with the drag of eq. (1); body-frame rotation
/// I w' = tau - w x (I w + J_m Omega e3) - K_rot w; q' = q (0, w) / 2. In still air.
pub fn rigid_body_rhs(v: &Vehicle, u: &Vector4<f64>, om: f64, s: &SVector<f64, 13>) -> SVector<f64, 13> {
    rigid_body_rhs_in_air(v, &Aero::default(), &Vector3::zeros(), u, om, s)
}

/// The same in the wind `wind` [m/s, world]: the drag of eq. (1) and the drag `aero` act against
/// the airspeed v - wind. In still air without `aero` it is [`rigid_body_rhs`] to the bit (v - 0
/// is v, and a zero `aero` is not added).
pub fn rigid_body_rhs_in_air<T: Real>(
    v: &Vehicle,
    aero: &Aero,
    wind: &Vector3<T>,
    u: &Vector4<T>,
    om: T,
    s: &SVector<T, 13>,
) -> SVector<T, 13> {
    let q = Quaternion::new(s[6], s[7], s[8], s[9]);
    let w = Vector3::new(s[10], s[11], s[12]);
    let vel = Vector3::new(s[3], s[4], s[5]);
    let v_air = vel - wind;
    // Thrust axis R e3 from the (not exactly unit inside RK4 stages) quaternion, normalised.
    let uq = UnitQuaternion::from_quaternion(q);
    let mut acc =
        (uq * Vector3::z()) * (u[0] / k::<T>(v.m)) + drag_acceleration(v, &v_air) - Vector3::z() * k::<T>(v.g);
    if !aero.is_zero() {
        acc += aero.force(&uq, &v_air) / k::<T>(v.m);
    }
    let inertia = v.inertia().cast::<T>();
    let h = inertia.component_mul(&w) + Vector3::z() * (k::<T>(v.j_m) * om);
    let tau = Vector3::new(u[1], u[2], u[3]);
    let dw = (tau - w.cross(&h) - v.k_rot.cast::<T>().component_mul(&w)).component_div(&inertia);
    let dq = q * Quaternion::new(T::zero(), w[0], w[1], w[2]) * k::<T>(0.5);
    let mut d = SVector::<T, 13>::zeros();
    d.fixed_rows_mut::<3>(0).copy_from(&vel);
    d.fixed_rows_mut::<3>(3).copy_from(&acc);
    d[6] = dq.w;
    d[7] = dq.i;
    d[8] = dq.j;
    d[9] = dq.k;
    d.fixed_rows_mut::<3>(10).copy_from(&dw);
    d
}
