//! Model Exchange, for both standards: what a continuous model provides ([`Continuous`], its
//! table of states [`MeInfo`]), and the bodies of the Model Exchange functions on an
//! [`Instance`] (the standard's crate names and guards them, as for Co-Simulation).
//!
//! The call sequence (FMI 2.0 section 3.2.3, FMI 3.0 section 3.2): Instantiated ->
//! Initialization Mode -> Event Mode (ExitInitializationMode) -> Continuous-Time Mode
//! (EnterContinuousTimeMode) -> Event Mode (EnterEventMode) ... -> Terminated. The states are
//! the core's [`State::EventMode`] and [`State::ContinuousTimeMode`]; each standard's table
//! says which function is allowed in them, and the one guard checks it.
//!
//! The model owns its continuous states (the importer's solver reads and writes them through
//! [`Continuous::states`] and [`Continuous::set_states`]); the runtime keeps the time, which
//! the importer sets. After the states, the time or an input changed, the next getter first
//! calls [`Continuous::refresh`] so that outputs answer them. The calls the solver makes at
//! every evaluation (SetTime, SetContinuousStates, GetDerivatives, GetEventIndicators) allocate
//! nothing unless they fail.

use crate::fmt::{Num, Time};
use crate::instance::{Body, Instance};
use crate::logging::{Category, Level, Log};
use crate::model::{Model, ModelError, Store};
use crate::states::{Dialect, State};

/// Which interface an instance was made for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Interface {
    #[default]
    CoSimulation,
    ModelExchange,
}

/// The continuous states of a model as its variable table declares them.
#[derive(Clone, Copy, Debug)]
pub struct MeInfo {
    /// The states' value references, in the order of the state vector (continuous Reals of
    /// the table).
    pub states: &'static [u32],
    /// Their derivatives' value references, in the same order (the derivative's XML names its
    /// state).
    pub derivatives: &'static [u32],
    /// The value references of the event indicators, in the order of the indicator vector
    /// (FMI 3.0 lists them in ModelStructure; FMI 2.0 counts them).
    pub event_indicators: &'static [u32],
    /// needsCompletedIntegratorStep (FMI 3.0) / not completedIntegratorStepNotNeeded (FMI 2.0).
    pub needs_completed_integrator_step: bool,
    /// The knowns (value references of states and inputs) each derivative depends on, in the
    /// order of the states (ModelStructure lists them); None: every known.
    pub derivative_dependencies: Option<&'static [&'static [u32]]>,
    /// Outputs whose dependencies in Model Exchange are not all the states, with their knowns
    /// (states and inputs); the others depend on the states.
    pub output_dependencies: &'static [(u32, &'static [u32])],
}

impl MeInfo {
    pub fn n_states(&self) -> usize {
        self.states.len()
    }
    pub fn n_event_indicators(&self) -> usize {
        self.event_indicators.len()
    }
    /// The state whose derivative is `vr`, if `vr` is a derivative.
    pub fn state_of(&self, vr: u32) -> Option<u32> {
        self.derivatives.iter().position(|&d| d == vr).map(|k| self.states[k])
    }
    /// Whether `vr` is a state or a derivative (an initial unknown in Model Exchange).
    pub fn is_state_or_derivative(&self, vr: u32) -> bool {
        self.states.contains(&vr) || self.derivatives.contains(&vr)
    }
    pub fn state_vrs(&self) -> &'static [u32] {
        self.states
    }
    /// The declared knowns of the derivative `vr`, if it is one and they are declared.
    pub fn derivative_knowns(&self, vr: u32) -> Option<&'static [u32]> {
        let k = self.derivatives.iter().position(|&d| d == vr)?;
        self.derivative_dependencies.map(|d| d[k])
    }
    /// The knowns of the output `vr` in Model Exchange: declared, or the states.
    pub fn output_knowns(&self, vr: u32) -> &'static [u32] {
        self.output_dependencies.iter().find(|(o, _)| *o == vr).map_or(self.states, |(_, k)| k)
    }
}

/// What an event update decided (fmi2EventInfo, fmi3UpdateDiscreteStates' outputs).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EventUpdate {
    /// Another update is needed at this time (event iteration).
    pub discrete_states_need_update: bool,
    pub terminate_simulation: bool,
    pub nominals_changed: bool,
    /// The continuous states were changed (re-initialise the solver).
    pub states_changed: bool,
    /// The next time event, a time of the importer (absolute), if any.
    pub next_event_time: Option<f64>,
}

/// What a continuous model adds to [`Model`] for Model Exchange. Its methods must not allocate
/// unless they fail (the solver calls the first four at every evaluation).
pub trait Continuous {
    /// The state vector (as long as [`MeInfo::states`]) into `x`.
    fn states(&self, x: &mut [f64]);
    /// Sets the state vector (the runtime has checked its length and that it is finite).
    fn set_states(&mut self, x: &[f64]);
    /// The derivatives at time `t` (absolute) with the inputs in `io`.
    fn derivatives(&mut self, io: &Store, t: f64, dx: &mut [f64]) -> Result<(), ModelError>;
    /// The event indicators at time `t` (a state event where one changes sign).
    fn event_indicators(&mut self, io: &Store, t: f64, z: &mut [f64]) -> Result<(), ModelError>;
    /// The nominal magnitudes of the states (default 1).
    fn nominals(&self, x: &mut [f64]) {
        x.fill(1.0);
    }
    /// Writes the outputs and the state and derivative variables of the current states, time
    /// and inputs into `io` (before a getter reads them).
    fn refresh(&mut self, io: &mut Store, t: f64) -> Result<(), ModelError>;
    /// The event update at time `t` in Event Mode (fmi2NewDiscreteStates,
    /// fmi3UpdateDiscreteStates): time, state and step events are handled here.
    fn update_discrete(&mut self, io: &mut Store, t: f64, log: &mut Log) -> Result<EventUpdate, ModelError>;
    /// A completed integrator step at `t`: Ok(true) asks for Event Mode (a step event).
    fn completed_integrator_step(&mut self, io: &mut Store, t: f64) -> Result<bool, ModelError> {
        let _ = (io, t);
        Ok(false)
    }
}

/// What CompletedIntegratorStep answers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StepEnd {
    pub enter_event_mode: bool,
    pub terminate_simulation: bool,
}

fn info<M: Model>() -> Body<&'static MeInfo> {
    M::model_exchange().ok_or_else(|| {
        format!("{} has no Model Exchange interface (it is a Co-Simulation FMU only)", M::info().model_identifier)
    })
}

impl<M: Model, D: Dialect> Instance<M, D> {
    /// Refuses a Model Exchange function on a Co-Simulation instance (the standards' tables
    /// share Instantiated, Initialization Mode and Terminated).
    fn me_only(&self) -> Body<&'static MeInfo> {
        let i = info::<M>()?;
        if self.interface() != Interface::ModelExchange {
            return Err("this instance was made for Co-Simulation, not Model Exchange".into());
        }
        Ok(i)
    }

    fn continuous(&mut self) -> Body<&mut dyn Continuous> {
        self.model_mut().continuous().ok_or_else(|| "the model has no continuous part".to_string())
    }

    /// EnterEventMode (from Continuous-Time Mode; in Event Mode it stays there).
    pub fn enter_event_mode(&mut self) -> Body<()> {
        self.me_only()?;
        self.set_state(State::EventMode);
        Ok(())
    }

    /// EnterContinuousTimeMode.
    pub fn enter_continuous_time_mode(&mut self) -> Body<()> {
        self.me_only()?;
        self.set_state(State::ContinuousTimeMode);
        Ok(())
    }

    /// The event update (NewDiscreteStates, UpdateDiscreteStates).
    pub fn update_discrete_states(&mut self) -> Body<EventUpdate> {
        self.me_only()?;
        let t = self.time();
        let (store, model, logger) = self.parts();
        let mut log = Log::new(logger);
        let c = model.continuous().ok_or("the model has no continuous part")?;
        let u = c.update_discrete(store, t, &mut log).map_err(|e| e.0)?;
        c.refresh(store, t).map_err(|e| e.0)?;
        self.clear_dirty();
        self.check_computed_reals()?;
        if let Some(te) = u.next_event_time {
            if !(te.is_finite() && te >= t) {
                return Err(format!(
                    "the model's next event time {} is not a finite time at or after t = {}",
                    Num(te),
                    Time(t)
                ));
            }
        }
        if u.terminate_simulation {
            self.log(Level::Ok, Category::EVENTS, format_args!("the model asks to terminate at t = {}", Time(t)));
        }
        Ok(u)
    }

    /// CompletedIntegratorStep.
    pub fn completed_integrator_step(&mut self) -> Body<StepEnd> {
        self.me_only()?;
        let t = self.time();
        let (store, model, _) = self.parts();
        let c = model.continuous().ok_or("the model has no continuous part")?;
        let enter = c.completed_integrator_step(store, t).map_err(|e| e.0)?;
        self.mark_dirty();
        Ok(StepEnd { enter_event_mode: enter, terminate_simulation: false })
    }

    /// SetTime: a finite time within the runtime's range, not before the start time.
    pub fn set_time(&mut self, t: f64) -> Body<()> {
        self.me_only()?;
        if !(t.is_finite() && t.abs() <= crate::instance::MAX_TIME) {
            return Err(format!("time = {} is not a finite time within +-{:e} s", Num(t), crate::instance::MAX_TIME));
        }
        if t < self.start_time() {
            return Err(format!("time = {} is before the start time {}", Num(t), Num(self.start_time())));
        }
        self.set_time_value(t);
        self.mark_dirty();
        Ok(())
    }

    /// In Initialization Mode the model is (re)initialized first; the solver's calls need no
    /// refresh of the outputs.
    fn initialized_in_init_mode(&mut self) -> Body<()> {
        if self.state() == State::InitializationMode {
            self.ensure_initialized_pub()?;
        }
        Ok(())
    }

    fn check_length(&self, n: usize, what: &str, expected: usize) -> Body<()> {
        if n == expected {
            Ok(())
        } else {
            Err(format!("{what} = {n}, but {} has {expected}", M::info().model_identifier))
        }
    }

    /// SetContinuousStates: every value checked finite before any is applied.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Body<()> {
        let i = self.me_only()?;
        self.check_length(x.len(), "nx", i.n_states())?;
        if let Some(k) = x.iter().position(|v| !v.is_finite()) {
            let vr = i.states[k];
            let name = self.variable(vr).map_or("?", |v| v.name);
            return Err(format!(
                "x[{k}] (state {name}, value reference {vr}) = {:?} is not finite; nothing was set",
                x[k]
            ));
        }
        self.continuous()?.set_states(x);
        self.mark_dirty();
        Ok(())
    }

    /// GetContinuousStates.
    pub fn get_continuous_states(&mut self, x: &mut [f64]) -> Body<()> {
        let i = self.me_only()?;
        self.check_length(x.len(), "nx", i.n_states())?;
        self.initialized_in_init_mode()?;
        self.continuous()?.states(x);
        Ok(())
    }

    /// GetNominalsOfContinuousStates.
    pub fn get_nominals(&mut self, x: &mut [f64]) -> Body<()> {
        let i = self.me_only()?;
        self.check_length(x.len(), "nx", i.n_states())?;
        self.continuous()?.nominals(x);
        Ok(())
    }

    /// GetDerivatives (GetContinuousStateDerivatives): the first non-finite one is an error
    /// naming it.
    pub fn get_derivatives(&mut self, dx: &mut [f64]) -> Body<()> {
        let i = self.me_only()?;
        self.check_length(dx.len(), "nx", i.n_states())?;
        self.initialized_in_init_mode()?;
        let t = self.time();
        let (store, model, _) = self.parts();
        let c = model.continuous().ok_or("the model has no continuous part")?;
        c.derivatives(store, t, dx).map_err(|e| e.0)?;
        if let Some(k) = dx.iter().position(|v| !v.is_finite()) {
            let vr = i.derivatives[k];
            let name = self.variable(vr).map_or("?", |v| v.name);
            return Err(format!("the model computed {name} (value reference {vr}) = {:?} at t = {}", dx[k], Time(t)));
        }
        Ok(())
    }

    /// GetEventIndicators.
    pub fn get_event_indicators(&mut self, z: &mut [f64]) -> Body<()> {
        let i = self.me_only()?;
        self.check_length(z.len(), "ni", i.n_event_indicators())?;
        self.initialized_in_init_mode()?;
        let t = self.time();
        let (store, model, _) = self.parts();
        let c = model.continuous().ok_or("the model has no continuous part")?;
        c.event_indicators(store, t, z).map_err(|e| e.0)?;
        if let Some(k) = z.iter().position(|v| !v.is_finite()) {
            let vr = i.event_indicators[k];
            let name = self.variable(vr).map_or("?", |v| v.name);
            return Err(format!(
                "the model computed event indicator {name} (value reference {vr}) = {:?} at t = {}",
                z[k],
                Time(t)
            ));
        }
        Ok(())
    }
}
