//! Sections 3.2 and 3.3: the adaptive sliding-mode attitude controller with an RBF network,
//! the position PID, the thrust and attitude set-points (eq. 55), and the set-point filter.

pub mod asmc;
pub mod filter;
pub mod plan;
pub mod position;

pub use asmc::{Asmc, AsmcGains};
pub use filter::SecondOrderFilter;
pub use position::{PositionGains, PositionPid};
pub mod spin;
