//! Aerodynamic drag against the airspeed beyond the paper's linear K4..K6 (docs/wind.md): the
//! rotor drag of the tilting rotors, linear in the airspeed in the body frame,
//! D = -R diag(dx, dy, dz) R^T v_air, and the frame's parasitic drag, quadratic in it,
//! P = -R |v_b| diag(cx, cy, cz) v_b with v_b = R^T v_air. Both are zero by default.

use nalgebra::{UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::{norm, Real};

#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Aero {
    /// Rotor drag dx, dy, dz along the body axes [N s/m]
    pub rotor_drag: Vector3<f64>,
    /// Parasitic drag cx, cy, cz along the body axes [N s^2/m^2]
    pub parasitic: Vector3<f64>,
}

impl Aero {
    /// No drag beyond K4..K6: the rigid body's equations skip the term (and keep their bits).
    pub fn is_zero(&self) -> bool {
        self.rotor_drag == Vector3::zeros() && self.parasitic == Vector3::zeros()
    }

    /// The world-frame drag force [N] on a body of attitude `r` (body to world) moving at
    /// `v_air` [m/s, world] through the air.
    pub fn force<T: Real>(&self, r: &UnitQuaternion<T>, v_air: &Vector3<T>) -> Vector3<T> {
        let vb = r.inverse_transform_vector(v_air);
        let fb = -(self.rotor_drag.cast::<T>() + self.parasitic.cast::<T>() * norm(&vb)).component_mul(&vb);
        r * fb
    }

    /// Why the coefficients cannot describe a drag, if they cannot (finite, non-negative).
    pub fn check(&self) -> Result<(), String> {
        if self.rotor_drag.iter().chain(self.parasitic.iter()).all(|c| c.is_finite() && *c >= 0.0) {
            Ok(())
        } else {
            Err(format!(
                "the drag coefficients rotor {:?} and parasitic {:?} are not finite non-negative numbers",
                self.rotor_drag.as_slice(),
                self.parasitic.as_slice()
            ))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drag_forces_match_their_formulas() {
        let a = Aero { rotor_drag: Vector3::new(0.3, 0.2, 0.5), parasitic: Vector3::new(0.01, 0.02, 0.04) };
        // Level: the body axes are the world axes.
        let v = Vector3::new(3.0f64, -4.0, 1.0);
        let f = a.force(&UnitQuaternion::identity(), &v);
        let n = v.norm();
        let want = Vector3::new(-(0.3 + 0.01 * n) * 3.0, (0.2 + 0.02 * n) * 4.0, -(0.5 + 0.04 * n) * 1.0);
        assert!((f - want).norm() < 1e-14, "{f} vs {want}");
        // Yawed by 90 degrees: body x is world y, so the world-y airspeed meets dx, cx.
        let r = UnitQuaternion::from_euler_angles(0.0, 0.0, std::f64::consts::FRAC_PI_2);
        let f = a.force(&r, &Vector3::new(0.0, 2.0, 0.0));
        assert!((f - Vector3::new(0.0, -(0.3 + 0.01 * 2.0) * 2.0, 0.0)).norm() < 1e-14, "{f}");
        // Pitched by 30 degrees, airspeed along world x: D = -R diag(d) R^T v, by matrices.
        let r = UnitQuaternion::from_euler_angles(0.0, std::f64::consts::FRAC_PI_6, 0.0);
        let m = r.to_rotation_matrix();
        let v = Vector3::new(5.0, 0.0, 0.0);
        let vb = m.transpose() * v;
        let d = nalgebra::Matrix3::from_diagonal(&(a.rotor_drag + a.parasitic * v.norm()));
        let want = -(m.matrix() * d * vb);
        assert!((a.force(&r, &v) - want).norm() < 1e-13);
        assert!(a.force(&r, &v).dot(&v) < 0.0, "drag opposes the airspeed");
        assert!(Aero::default().is_zero() && !a.is_zero());
        assert!(Aero { parasitic: Vector3::new(0.0, -1.0, 0.0), ..a }.check().is_err());
        assert!(a.check().is_ok());
    }
}
