//! ZYX Euler-angle kinematics: the body-to-world rotation and the relation between the Euler
//! angle rates and the body rates p, q, r.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};

use crate::{k, Real};

/// The rotation body -> world of ZYX Euler angles; its third column is the thrust direction.
pub fn rotation_zyx(e: &Vector3<f64>) -> Matrix3<f64> {
    *UnitQuaternion::from_euler_angles(e[0], e[1], e[2]).to_rotation_matrix().matrix()
}

/// Body rates from ZYX Euler angles and their rates.
pub fn body_from_euler_rates(e: &Vector3<f64>, de: &Vector3<f64>) -> Vector3<f64> {
    let (sp, cp) = e[0].sin_cos();
    let (st, ct) = e[1].sin_cos();
    Vector3::new(de[0] - st * de[2], cp * de[1] + sp * ct * de[2], -sp * de[1] + cp * ct * de[2])
}

/// ZYX Euler angle rates from the body rates `w`.
pub fn euler_rates_from_body<T: Real>(e: &Vector3<T>, w: &Vector3<T>) -> Vector3<T> {
    let (sp, cp) = e[0].sin_cos();
    let (st, ct) = e[1].sin_cos();
    // Singular at theta = +-90 degrees (a tumbling vehicle): kept finite rather than Inf.
    let tiny = k::<T>(1e-9);
    let ct = if ct.abs() < tiny { tiny.copysign(ct) } else { ct };
    let a = w[1] * sp + w[2] * cp;
    Vector3::new(w[0] + a * st / ct, w[1] * cp - w[2] * sp, a / ct)
}

/// W(e) of omega = W(e) e' ([`body_from_euler_rates`] as a matrix; W[(2, 2)] is
/// cos(phi) cos(theta)), and W'(e, e') e', the part of the body angular acceleration the Euler
/// rates give by themselves (omega' = W e'' + W' e'): both of one sin_cos of each angle.
pub fn euler_rate_terms(e: &Vector3<f64>, de: &Vector3<f64>) -> (Matrix3<f64>, Vector3<f64>) {
    let (sp, cp) = e[0].sin_cos();
    let (st, ct) = e[1].sin_cos();
    let (dp, dt, ds) = (de[0], de[1], de[2]);
    let w = Matrix3::new(1.0, 0.0, -st, 0.0, cp, sp * ct, 0.0, -sp, cp * ct);
    let coupling = Vector3::new(
        -ct * dt * ds,
        -sp * dp * dt + (cp * ct * dp - sp * st * dt) * ds,
        -cp * dp * dt - (sp * ct * dp + cp * st * dt) * ds,
    );
    (w, coupling)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_body_rate_coupling_is_the_derivative_of_w_along_the_rates() {
        // along e(t) = e0 + de t (e'' = 0), omega' is W' e' alone
        let (e0, de) = (Vector3::new(0.4, -0.3, 0.9), Vector3::new(1.5, -2.0, 3.0));
        let h = 1e-6;
        let w = |t: f64| body_from_euler_rates(&(e0 + de * t), &de);
        let numeric = (w(h) - w(-h)) / (2.0 * h);
        let (w0, coupling) = euler_rate_terms(&e0, &de);
        assert!((numeric - coupling).norm() < 1e-7, "{numeric}");
        assert!((w0 * de - body_from_euler_rates(&e0, &de)).norm() < 1e-15);
    }

    #[test]
    fn rates_round_trip_and_thrust_axis() {
        let e = Vector3::new(0.3, -0.2, 1.1);
        let de = Vector3::new(0.5, -0.7, 2.0);
        let w = body_from_euler_rates(&e, &de);
        assert!((euler_rates_from_body(&e, &w) - de).norm() < 1e-12);
        let r = rotation_zyx(&Vector3::new(0.0, 0.4, 0.0));
        assert!((r[(0, 2)] - 0.4f64.sin()).abs() < 1e-15, "pitch up tilts the thrust towards +x");
    }
}
