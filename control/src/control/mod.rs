//! Sections 3.2 and 3.3: the adaptive sliding-mode attitude controller with an RBF network,
//! the position PID, the thrust and attitude set-points (eq. 55), and the set-point filter;
//! the spin mode (ftc_mode 2) and its planned transition.

pub mod asmc;
pub mod attitude;
pub mod filter;
pub mod plan;
pub mod position;
pub mod references;
pub mod shape;
pub mod spin;

pub use asmc::{Asmc, AsmcGains};
pub use filter::SecondOrderFilter;
pub use position::{PositionGains, PositionPid};
pub use shape::{Reach, ShapeLimits, Shaper};

/// The angle in [-pi, pi).
pub fn wrap_pi(a: f64) -> f64 {
    (a + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI
}

/// The whole turns (a multiple of 2 pi) nearest to the angle `a`: a - whole_turns(a) is within
/// [-pi, pi].
pub fn whole_turns(a: f64) -> f64 {
    std::f64::consts::TAU * (a / std::f64::consts::TAU).round()
}
