//! The safe API of the calls both standards share ([`Call`]) with one signature: a standard's
//! instance holds a core, says where ([`Shared::core_mut`]), and has these methods, each the
//! call under the standard's guard and name.

use crate::instance::{Error, Instance};
use crate::me::StepEnd;
use crate::model::Model;
use crate::states::{Call, Dialect};

pub trait Shared<M: Model, D: Dialect> {
    /// The core the standard's instance holds.
    fn core_mut(&mut self) -> &mut Instance<M, D>;

    /// SetDebugLogging: `categories` as the model declares them, none for all.
    fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), Error> {
        self.core_mut().call(Call::SetDebugLogging, |c| c.logger.set_debug_logging(on, categories))
    }
    /// CompletedIntegratorStep (Model Exchange): (enterEventMode, terminateSimulation).
    fn completed_integrator_step(&mut self) -> Result<StepEnd, Error> {
        self.core_mut().call(Call::CompletedIntegratorStep, |c| c.completed_integrator_step())
    }
    fn set_continuous_states(&mut self, x: &[f64]) -> Result<(), Error> {
        self.core_mut().call(Call::SetContinuousStates, |c| c.set_continuous_states(x))
    }
    /// GetDerivatives (FMI 2.0), GetContinuousStateDerivatives (FMI 3.0).
    fn get_derivatives(&mut self, dx: &mut [f64]) -> Result<(), Error> {
        self.core_mut().call(Call::GetDerivatives, |c| c.get_derivatives(dx))
    }
    fn get_event_indicators(&mut self, z: &mut [f64]) -> Result<(), Error> {
        self.core_mut().call(Call::GetEventIndicators, |c| c.get_event_indicators(z))
    }
    fn get_continuous_states(&mut self, x: &mut [f64]) -> Result<(), Error> {
        self.core_mut().call(Call::GetContinuousStates, |c| c.get_continuous_states(x))
    }
    fn get_nominals_of_continuous_states(&mut self, x: &mut [f64]) -> Result<(), Error> {
        self.core_mut().call(Call::GetNominals, |c| c.get_nominals(x))
    }
}
