//! The quadcopter model that the controller and the plant share (docs/equations.md, Section 2 of
//! the paper): the vehicle parameters ([`vehicle`]), eq. (2) and its inverse ([`mixer`]), the ZYX
//! kinematics ([`kinematics`]), the gyroscopic and drag terms of eq. (1) and the rigid body's
//! equations of motion ([`dynamics`]), the aerodynamic drag against the airspeed ([`aero`]), and
//! the rotors' lag ([`motor`]).
//!
//! Frames (docs/design.md): z up, ZYX Euler angles, rotor 1 at +x, 2 at -y, 3 at -x, 4 at +y;
//! rotors 1 and 3 spin about -z (their reaction torque is +z).
#![forbid(unsafe_code)]

pub mod aero;
pub mod dynamics;
pub mod kinematics;
pub mod mixer;
pub mod motor;
pub mod vehicle;

pub use vehicle::{Vehicle, VehicleParam, VEHICLE_PARAMS};

/// The scalar the plant's equations are written in: f64 for the simulation, a dual number for
/// their exact derivatives (the plant's Jacobian, docs/model_exchange.md). The equations are
/// written once, generic over it; for f64 they are the same operations as written.
pub trait Real: nalgebra::RealField + Copy {}
impl<T: nalgebra::RealField + Copy> Real for T {}

/// A constant (a parameter) in the scalar `T`.
#[inline(always)]
pub fn k<T: Real>(x: f64) -> T {
    nalgebra::convert(x)
}

/// |v|, with the derivative 0 at v = 0 (where |v| has none: the drag |v| v and the floors that
/// use it are flat there).
#[inline]
pub fn norm<T: Real>(v: &nalgebra::Vector3<T>) -> T {
    if v.norm_squared() == T::zero() {
        T::zero()
    } else {
        v.norm()
    }
}
