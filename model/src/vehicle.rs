//! The vehicle parameters: one descriptor table that both FMUs' variable tables, their XML and
//! docs are generated from, and the [`Vehicle`] they are read into.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// One vehicle parameter: name (as the FMU variable), unit, default, lower bound, description.
#[derive(Clone, Copy, Debug)]
pub struct VehicleParam {
    pub name: &'static str,
    pub unit: &'static str,
    pub default: f64,
    pub min: f64,
    pub description: &'static str,
}

const fn vp(name: &'static str, unit: &'static str, default: f64, min: f64, description: &'static str) -> VehicleParam {
    VehicleParam { name, unit, default, min, description }
}

/// The OS4 parameter set of the paper's Table 1; the drag coefficients K1..K6 are assumed (the
/// paper gives none). The order is that of [`Vehicle::to_array`].
pub const VEHICLE_PARAMS: [VehicleParam; 15] = [
    vp("m", "kg", 0.65, 1e-6, "Mass"),
    vp("L", "m", 0.23, 1e-6, "Arm length"),
    vp("Ix", "kg.m2", 7.5e-3, 1e-9, "Moment of inertia about body x"),
    vp("Iy", "kg.m2", 7.5e-3, 1e-9, "Moment of inertia about body y"),
    vp("Iz", "kg.m2", 1.3e-2, 1e-9, "Moment of inertia about body z"),
    vp("b", "N.s2", 3.13e-5, 1e-12, "Thrust coefficient (F = b w^2)"),
    vp("d", "N.m.s2", 7.5e-7, 0.0, "Drag torque coefficient (tau = d w^2)"),
    vp("J_m", "kg.m2", 6.0e-5, 0.0, "Rotor inertia (gyroscopic term)"),
    vp("K1", "N.m.s", 0.012, 0.0, "Rotational drag about x (assumed: not in the paper)"),
    vp("K2", "N.m.s", 0.012, 0.0, "Rotational drag about y (assumed)"),
    vp("K3", "N.m.s", 0.012, 0.0, "Rotational drag about z (assumed)"),
    vp("K4", "N.s/m", 0.01, 0.0, "Translational drag along x (assumed)"),
    vp("K5", "N.s/m", 0.01, 0.0, "Translational drag along y (assumed)"),
    vp("K6", "N.s/m", 0.01, 0.0, "Translational drag along z (assumed)"),
    vp("g", "m/s2", 9.81, 0.0, "Gravity"),
];

/// Vehicle parameters (docs/equations.md, "Vehicle").
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Vehicle {
    pub m: f64,
    pub l: f64,
    pub ix: f64,
    pub iy: f64,
    pub iz: f64,
    pub b: f64,
    pub d: f64,
    pub j_m: f64,
    /// Rotational drag K1, K2, K3 [N m s]
    pub k_rot: Vector3<f64>,
    /// Translational drag K4, K5, K6 [N s/m]
    pub k_tr: Vector3<f64>,
    pub g: f64,
}

impl Default for Vehicle {
    fn default() -> Self {
        Vehicle::from_array(&VEHICLE_PARAMS.map(|p| p.default))
    }
}

impl Vehicle {
    /// From values in the order of [`VEHICLE_PARAMS`].
    pub fn from_array(a: &[f64; 15]) -> Self {
        Vehicle {
            m: a[0],
            l: a[1],
            ix: a[2],
            iy: a[3],
            iz: a[4],
            b: a[5],
            d: a[6],
            j_m: a[7],
            k_rot: Vector3::new(a[8], a[9], a[10]),
            k_tr: Vector3::new(a[11], a[12], a[13]),
            g: a[14],
        }
    }

    /// The values in the order of [`VEHICLE_PARAMS`].
    pub fn to_array(&self) -> [f64; 15] {
        let (r, t) = (self.k_rot, self.k_tr);
        [
            self.m, self.l, self.ix, self.iy, self.iz, self.b, self.d, self.j_m, r[0], r[1], r[2], t[0], t[1], t[2],
            self.g,
        ]
    }

    /// Why the parameters cannot describe a vehicle, if they cannot (each at or above its
    /// table minimum and finite).
    pub fn check(&self) -> Result<(), String> {
        for (p, x) in VEHICLE_PARAMS.iter().zip(self.to_array()) {
            if !x.is_finite() || x < p.min {
                return Err(format!("vehicle parameter {} = {x} is not a finite value >= {}", p.name, p.min));
            }
        }
        Ok(())
    }

    pub fn hover_thrust(&self) -> f64 {
        self.m * self.g / 4.0
    }

    pub fn inertia(&self) -> Vector3<f64> {
        Vector3::new(self.ix, self.iy, self.iz)
    }

    /// The ratio d/b of the yaw row of eq. (2).
    pub fn d_over_b(&self) -> f64 {
        self.d / self.b
    }

    /// Residual rotor speed Omega = w2 + w4 - w1 - w3, with w_i = sign(F_i) sqrt(|F_i| / b)
    /// (docs/equations.md: the paper's printed pairing does not match counter-rotating rotors).
    /// A stopped rotor (F_i = 0, with its sign) turns at 0; the derivative of its speed, unbounded
    /// there, is taken as 0 (the plant's Jacobian: a lost rotor stays stopped).
    pub fn omega_r<T: crate::Real>(&self, f: &nalgebra::Vector4<T>) -> T {
        let b = crate::k::<T>(self.b);
        let w = f.map(|fi| if fi == T::zero() { fi * T::zero() } else { fi.signum() * (fi.abs() / b).sqrt() });
        w[1] + w[3] - w[0] - w[2]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_and_struct_agree() {
        let v = Vehicle::default();
        assert_eq!(Vehicle::from_array(&v.to_array()), v);
        assert_eq!(v.m, 0.65);
        assert_eq!(v.k_tr[2], 0.01);
        assert!((v.hover_thrust() - 1.594125).abs() < 1e-12);
        assert!(v.check().is_ok());
        let bad = Vehicle { l: f64::NAN, ..v };
        assert!(bad.check().unwrap_err().contains("L = NaN"));
    }
}
