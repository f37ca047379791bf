//! The plant over communication steps: RK4 sub-steps of at most [`MAX_SUBSTEP`] landing exactly
//! on the end of the step, the fault schedule, and sensor noise drawn once per communication
//! point. Time is counted from the start (the sum of the steps), never as an absolute time, so
//! a flight is the same bit for bit whatever the master's start time.

use nalgebra::{Vector3, Vector4};
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use crate::{Contact, Ground, ModelKind, Quad, Rotors, Vehicle};

/// Largest internal sub-step [s].
pub const MAX_SUBSTEP: f64 = 1e-3;

/// Everything the plant is built from at initialization.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimConfig {
    pub vehicle: Vehicle,
    pub kind: ModelKind,
    pub f_max: f64,
    pub thrust_limits: bool,
    pub motor_tau: f64,
    /// The reaction torque of the rotors' speed changes (Quad::substep; false: the paper's eq. 1)
    pub rotor_reaction: bool,
    pub pos0: Vector3<f64>,
    pub psi0: f64,
    pub ground: bool,
    pub crash_speed: f64,
    /// Scheduled fault: rotor 1..4 (0 none), time since the start [s], loss of effectiveness
    pub fault: (usize, f64, f64),
    /// Noise standard deviations: angles, rates, positions, velocities
    pub noise: [f64; 4],
    pub seed: u64,
    /// Most sub-steps one `advance` may take (the bound on the work of one step)
    pub max_substeps: u64,
}

/// What the sensors report at a communication point (noise included) and the rotor and ground
/// state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measurement {
    pub pos: Vector3<f64>,
    pub vel: Vector3<f64>,
    pub euler: Vector3<f64>,
    pub euler_rates: Vector3<f64>,
    pub body_rates: Vector3<f64>,
    pub produced: Vector4<f64>,
    pub ground: Ground,
}

/// What a step reports for the log.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SimEvent {
    /// The scheduled fault acted from this time since the start.
    FaultActive {
        rotor: usize,
        loss: f64,
        at: f64,
    },
    Touchdown {
        speed: f64,
        crashed: bool,
        at: f64,
    },
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sim {
    pub quad: Quad,
    rng: ChaCha8Rng,
    fault: (usize, f64, f64),
    fault_active: bool,
    noise: [f64; 4],
    max_substeps: u64,
    /// Time since the start [s]
    pub elapsed: f64,
}

impl Sim {
    pub fn new(c: &SimConfig) -> Result<Self, String> {
        c.vehicle.check()?;
        let mut rotors = Rotors::new(c.f_max, c.thrust_limits, c.motor_tau);
        rotors.reaction = c.rotor_reaction;
        let quad = Quad::new(c.vehicle, c.kind, c.pos0, c.psi0, rotors, c.ground, c.crash_speed);
        Ok(Sim {
            quad,
            rng: ChaCha8Rng::seed_from_u64(c.seed),
            fault: c.fault,
            fault_active: false,
            noise: c.noise,
            max_substeps: c.max_substeps,
            elapsed: 0.0,
        })
    }

    fn gauss(&mut self, sigma: f64) -> f64 {
        if sigma > 0.0 {
            let n: f64 = StandardNormal.sample(&mut self.rng);
            sigma * n
        } else {
            0.0
        }
    }

    /// The measurement at this communication point (draws the noise: call once per point).
    pub fn measure(&mut self) -> Measurement {
        let o = self.quad.dyn_.outputs();
        let [na, nr, np, nv] = self.noise;
        let mut noisy =
            |x: Vector3<f64>, s: f64| Vector3::new(x[0] + self.gauss(s), x[1] + self.gauss(s), x[2] + self.gauss(s));
        // The order of the draws is the order of the plant's outputs (same seed, same noise).
        let pos = noisy(o.pos, np);
        let vel = noisy(o.vel, nv);
        let euler = noisy(o.euler, na);
        let euler_rates = noisy(o.euler_rates, nr);
        let body_rates = noisy(o.body_rates, nr);
        Measurement {
            pos,
            vel,
            euler,
            euler_rates,
            body_rates,
            produced: self.quad.rotors.produced,
            ground: self.quad.ground,
        }
    }

    /// Advances by `h` with the commands, input losses and offsets held. Refuses, before any
    /// work, a step that needs more than `max_substeps` sub-steps.
    pub fn advance(
        &mut self,
        cmd: &Vector4<f64>,
        loss_in: &Vector4<f64>,
        offset: &Vector4<f64>,
        h: f64,
        mut on_event: impl FnMut(SimEvent),
    ) -> Result<(), String> {
        let n = ((h / MAX_SUBSTEP) - 1e-9).ceil().max(1.0);
        if !(h.is_finite() && h >= 0.0) || n > self.max_substeps as f64 {
            return Err(format!(
                "the step h = {h} s needs {n} sub-steps of at most {MAX_SUBSTEP} s, more than max_substeps = {}",
                self.max_substeps
            ));
        }
        let hs = h / n;
        let (rotor, t_fault, l_fault) = self.fault;
        for k in 0..n as u64 {
            let tk = self.elapsed + k as f64 * hs;
            let mut loss = *loss_in;
            // A tolerance of a millionth of a sub-step: a fault scheduled on a sub-step boundary
            // acts from that sub-step.
            if rotor > 0 && tk >= t_fault - 1e-6 * hs {
                // Two independent losses of one rotor combine multiplicatively.
                loss[rotor - 1] = 1.0 - (1.0 - loss[rotor - 1]) * (1.0 - l_fault);
                if !self.fault_active {
                    self.fault_active = true;
                    on_event(SimEvent::FaultActive { rotor, loss: l_fault, at: tk });
                }
            }
            if let Contact::Touchdown { speed, crashed } = self.quad.substep(cmd, &loss, offset, hs) {
                on_event(SimEvent::Touchdown { speed, crashed, at: tk + hs });
            }
        }
        self.elapsed += h;
        self.check()
    }

    /// Why the state is not one to continue from, if it is not (non-finite, or a forged state).
    pub fn check(&self) -> Result<(), String> {
        let o = self.quad.dyn_.outputs();
        let all = o.pos.iter().chain(o.vel.iter()).chain(o.euler.iter()).chain(o.body_rates.iter());
        let r = &self.quad.rotors;
        if all.chain(r.lagged.iter()).chain(r.produced.iter()).any(|x| !x.is_finite()) {
            return Err("the plant state is not finite".into());
        }
        if !(self.elapsed.is_finite() && self.elapsed >= 0.0) {
            return Err(format!("the elapsed time {} is not a finite non-negative time", self.elapsed));
        }
        if self.fault.0 > 4 || !(0.0..=1.0).contains(&self.fault.2) || self.fault.1.is_nan() {
            return Err(format!("the fault schedule {:?} is not rotor 0..4 with a loss in [0, 1]", self.fault));
        }
        if self.noise.iter().any(|s| !(s.is_finite() && *s >= 0.0)) || !(r.tau.is_finite() && r.tau >= 0.0) {
            return Err("a noise level or the motor lag is not a finite non-negative number".into());
        }
        self.quad.vehicle.check()
    }
}
