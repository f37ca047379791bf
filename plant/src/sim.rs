//! The plant over communication steps: RK4 sub-steps of at most [`MAX_SUBSTEP`] landing exactly
//! on the end of the step, the fault schedule, and sensor noise drawn once per communication
//! point. Time is counted from the start (the sum of the steps), never as an absolute time, so
//! a flight is the same bit for bit whatever the master's start time.

use nalgebra::{Vector3, Vector4};
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use crate::wind::{Wind, FT, H_MIN};
use crate::{Contact, Ground, ModelKind, Quad, Rotors, Vehicle};
use quad_model::aero::Aero;

pub mod me;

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

/// The wind, the drag against the airspeed and the motors' spin-down (docs/wind.md), read at
/// initialization beside [`SimConfig`]. The default is still air, no drag beyond K4..K6 and a
/// spin-down as fast as the spin-up: the flights of [`SimConfig`] alone, to the bit. Wind and drag
/// act on the rigid body (model 2); the paper's eq. (1) refuses them.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Environment {
    /// Mean wind speed [m/s] (at 20 ft with `wind_shear`, at every altitude without)
    pub wind_speed: f64,
    /// The azimuth the wind blows from [rad], about +z from +x (0: from +x, blowing towards -x)
    pub wind_from: f64,
    /// The mean wind follows the MIL-F-8785C logarithmic profile with altitude
    pub wind_shear: bool,
    /// The profile's surface roughness z0 [m] (0.15 ft, MIL-F-8785C's terminal flight phase)
    pub wind_z0: f64,
    /// Dryden turbulence: the wind speed at 20 ft that sets its intensity, W20 [m/s] (0: none;
    /// light 15 kt, moderate 30 kt, severe 45 kt: wind::W20_LIGHT ..)
    pub turbulence_w20: f64,
    /// The least speed at which the vehicle crosses the frozen turbulence and gust [m/s]
    pub advection_min_speed: f64,
    /// The gust's peak speed [m/s] (0: no gust)
    pub gust_amplitude: f64,
    /// The distance over which the gust builds up, d_m of MIL-F-8785C [m]
    pub gust_length: f64,
    /// The distance over which it holds its peak before dying out over gust_length [m]
    /// (negative: it holds for ever, MIL-F-8785C's form)
    pub gust_hold: f64,
    /// The azimuth the gust blows from [rad] (as wind_from)
    pub gust_from: f64,
    /// The gust's angle above the horizontal [rad] (pi/2: an updraft)
    pub gust_elevation: f64,
    /// When the gust starts, since the start of the simulation [s]
    pub gust_start: f64,
    /// Rotor drag dx, dy, dz along the body axes [N s/m] (quad_model::aero)
    pub rotor_drag: Vector3<f64>,
    /// Parasitic drag cx, cy, cz along the body axes [N s^2/m^2]
    pub parasitic_drag: Vector3<f64>,
    /// The motors' time constant while braking [s] (negative: motor_tau)
    pub motor_tau_down: f64,
}

impl Default for Environment {
    fn default() -> Self {
        Environment {
            wind_speed: 0.0,
            wind_from: 0.0,
            wind_shear: false,
            wind_z0: 0.15 * FT,
            turbulence_w20: 0.0,
            advection_min_speed: 1.0,
            gust_amplitude: 0.0,
            gust_length: 5.0,
            gust_hold: 0.0,
            gust_from: 0.0,
            gust_elevation: 0.0,
            gust_start: 0.0,
            rotor_drag: Vector3::zeros(),
            parasitic_drag: Vector3::zeros(),
            motor_tau_down: -1.0,
        }
    }
}

impl Environment {
    pub fn aero(&self) -> Aero {
        Aero { rotor_drag: self.rotor_drag, parasitic: self.parasitic_drag }
    }

    /// No wind and no drag beyond K4..K6 configured (the wind input may still blow).
    pub fn still_air(&self) -> bool {
        self.wind_speed == 0.0 && self.turbulence_w20 == 0.0 && self.gust_amplitude == 0.0 && self.aero().is_zero()
    }

    /// Why the settings cannot describe the air, if they cannot.
    pub fn check(&self) -> Result<(), String> {
        let e = self;
        let reals = [
            ("wind_speed", e.wind_speed),
            ("wind_from", e.wind_from),
            ("wind_z0", e.wind_z0),
            ("turbulence_w20", e.turbulence_w20),
            ("advection_min_speed", e.advection_min_speed),
            ("gust_amplitude", e.gust_amplitude),
            ("gust_length", e.gust_length),
            ("gust_hold", e.gust_hold),
            ("gust_from", e.gust_from),
            ("gust_elevation", e.gust_elevation),
            ("gust_start", e.gust_start),
            ("motor_tau_down", e.motor_tau_down),
        ];
        if let Some((name, x)) = reals.iter().find(|(_, x)| !x.is_finite()) {
            return Err(format!("{name} = {x} is not finite"));
        }
        if e.wind_speed < 0.0 || e.turbulence_w20 < 0.0 {
            return Err("wind_speed and turbulence_w20 must not be negative".into());
        }
        if !(e.wind_z0 > 0.0 && e.wind_z0 < H_MIN) {
            return Err(format!("wind_z0 = {} m must lie in (0, {H_MIN}) m (below 3 ft)", e.wind_z0));
        }
        if !(e.advection_min_speed > 0.0 && e.gust_length > 0.0) {
            return Err("advection_min_speed and gust_length must be positive".into());
        }
        e.aero().check()
    }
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
    /// The wind at the vehicle [m/s, world] (no noise; zero for the paper's model)
    pub wind: Vector3<f64>,
    /// The airspeed |v - wind| [m/s] (no noise)
    pub airspeed: f64,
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
    pub wind: Wind,
}

impl Sim {
    /// In still air (Environment::default()).
    pub fn new(c: &SimConfig) -> Result<Self, String> {
        Self::with_environment(c, &Environment::default())
    }

    pub fn with_environment(c: &SimConfig, env: &Environment) -> Result<Self, String> {
        c.vehicle.check()?;
        env.check()?;
        if c.kind == ModelKind::Paper && !env.still_air() {
            return Err("wind and drag against the airspeed need the rigid body (model 2): model 1 is the \
                paper's eq. (1) in still air"
                .into());
        }
        if c.ground && c.pos0[2] < 0.0 {
            // z is up from the ground: a negative start is a z-down (NED) altitude, or a typo.
            return Err(format!(
                "z0 = {:?} m is below the ground (z points up and 0 is on the ground: {:?} m up is z0 = {:?})",
                c.pos0[2], -c.pos0[2], -c.pos0[2]
            ));
        }
        let mut rotors = Rotors::new(c.f_max, c.thrust_limits, c.motor_tau);
        rotors.reaction = c.rotor_reaction;
        if env.motor_tau_down >= 0.0 {
            rotors.tau_down = env.motor_tau_down;
        }
        let mut quad = Quad::new(c.vehicle, c.kind, c.pos0, c.psi0, rotors, c.ground, c.crash_speed);
        quad.aero = env.aero();
        Ok(Sim {
            quad,
            rng: ChaCha8Rng::seed_from_u64(c.seed),
            fault: c.fault,
            fault_active: false,
            noise: c.noise,
            max_substeps: c.max_substeps,
            elapsed: 0.0,
            wind: Wind::new(env, c.seed),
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

    /// The wind at the vehicle now [m/s, world]: the one the next sub-step flies in (none for
    /// the paper's model, which flies in still air).
    pub fn wind_at_vehicle(&self) -> Vector3<f64> {
        match self.quad.dyn_ {
            crate::Dynamics::Paper(_) => Vector3::zeros(),
            crate::Dynamics::RigidBody(..) => self.wind.at(&self.quad.dyn_.pos()),
        }
    }

    /// Sets the world-frame wind input [m/s], added to the wind model's and held until set again.
    pub fn set_wind_input(&mut self, w: Vector3<f64>) {
        self.wind.input = w;
    }

    /// The thrusts at the start, before any step, with the inputs `u`: what the rotors give in
    /// their start state (hover trim in the air, at rest on the ground; without a lag, the
    /// command), as Model Exchange reports them (Sim::me_thrust).
    pub fn set_start_thrust(&mut self, u: &me::Inputs) {
        self.quad.rotors.produced = self.me_thrust(u);
    }

    /// The measurement at this communication point (draws the noise: call once per point).
    pub fn measure(&mut self) -> Measurement {
        let o = self.quad.dyn_.outputs();
        let wind = self.wind_at_vehicle();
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
            wind,
            airspeed: (o.vel - wind).norm(),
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
            // The wind is held over the sub-step; the turbulence and the gust then move on by
            // the distance the vehicle crossed.
            let (pos, vel) = (self.quad.dyn_.pos(), self.quad.dyn_.vel());
            self.quad.wind = self.wind_at_vehicle();
            if let Contact::Touchdown { speed, crashed } = self.quad.substep(cmd, &loss, offset, hs) {
                on_event(SimEvent::Touchdown { speed, crashed, at: tk + hs });
            }
            self.wind.advance(&pos, &vel, tk, hs);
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
        let lags = [r.tau, r.tau_down];
        if self.noise.iter().chain(lags.iter()).any(|s| !(s.is_finite() && *s >= 0.0)) {
            return Err("a noise level or the motor lag is not a finite non-negative number".into());
        }
        if self.wind.input.iter().any(|w| !w.is_finite()) {
            return Err("the wind input is not finite".into());
        }
        self.quad.vehicle.check()
    }
}
