//! Partial derivatives, for both standards: the bodies of fmi2GetDirectionalDerivative,
//! fmi3GetDirectionalDerivative and fmi3GetAdjointDerivative on an [`Instance`] (the standard's
//! crate names and guards them). The model computes J v ([`Model::directional_derivative`]);
//! here the arguments are checked, each refusal an error naming the argument, the variable and
//! the value, before the model is asked.
//!
//! The knowns and unknowns (FMI 2.0 sections 3.2.1 and 4.2.1, FMI 3.0 section 3.2.4): in Model
//! Exchange the unknowns are derivatives and outputs and the knowns continuous states and inputs;
//! in Co-Simulation the unknowns are outputs and the knowns inputs (the output function at the
//! communication point). Every one a Real (Float64) variable of the model.

use crate::fmt::Num;
use crate::instance::{Body, Instance};
use crate::me::Interface;
use crate::model::{Model, Type};
use crate::states::{Dialect, State};

/// The unknowns an adjoint derivative asks of the model in one directional derivative: a
/// buffer on the stack (no allocation).
const CHUNK: usize = 64;

/// Which role a value reference is checked for.
#[derive(Clone, Copy, PartialEq)]
enum Role {
    Unknown,
    Known,
}

impl<M: Model, D: Dialect> Instance<M, D> {
    /// Why `vr` cannot be a known or an unknown of this instance's interface, if it cannot.
    fn check_role(&self, vr: u32, role: Role, arg: &str, k: usize) -> Body<()> {
        let Some(v) = self.variable(vr) else {
            return Err(format!("{arg}[{k}] = {vr} is not a value reference of {}", M::info().model_identifier));
        };
        let me = M::model_exchange().filter(|_| self.interface() == Interface::ModelExchange);
        let ok = matches!(v.ty, Type::Real { .. })
            && match role {
                Role::Unknown => v.is_output() || me.is_some_and(|m| m.state_of(vr).is_some()),
                Role::Known => v.causality == crate::Causality::Input || me.is_some_and(|m| m.states.contains(&vr)),
            };
        if ok {
            return Ok(());
        }
        let what = match (role, me.is_some()) {
            (Role::Unknown, true) => "a Real output or state derivative",
            (Role::Unknown, false) => "a Real output (Co-Simulation: the output function at the communication point)",
            (Role::Known, true) => "a Real input or continuous state",
            (Role::Known, false) => "a Real input (Co-Simulation)",
        };
        Err(format!("{arg}[{k}] = {vr} ({}) is not {what}", v.name))
    }

    /// The checks both functions share: provided, lengths, value references, a finite seed,
    /// and the model initialized in Initialization Mode.
    fn check_partials(&mut self, unknowns: &[u32], knowns: &[u32], seed: &[f64], n_seed: (&str, usize)) -> Body<()> {
        if !M::provides_directional_derivatives() {
            return Err("not supported (the model description says providesDirectionalDerivative(s) = false)".into());
        }
        if seed.len() != n_seed.1 {
            return Err(format!("the seed has {} values, but {} = {}", seed.len(), n_seed.0, n_seed.1));
        }
        for (k, &vr) in unknowns.iter().enumerate() {
            self.check_role(vr, Role::Unknown, "unknowns", k)?;
        }
        for (k, &vr) in knowns.iter().enumerate() {
            self.check_role(vr, Role::Known, "knowns", k)?;
        }
        if let Some(k) = seed.iter().position(|s| !s.is_finite()) {
            return Err(format!("seed[{k}] = {} is not finite", Num(seed[k])));
        }
        // Nothing asked needs nothing computed (and no initialization).
        if self.state() == State::InitializationMode && !unknowns.is_empty() {
            self.ensure_initialized_pub()?;
        }
        Ok(())
    }

    /// The model's J `seed` into `out`, every value checked finite.
    fn partials(&mut self, unknowns: &[u32], knowns: &[u32], seed: &[f64], out: &mut [f64]) -> Body<()> {
        let interface = self.interface();
        let (store, model, _) = self.parts();
        model.directional_derivative(store, interface, unknowns, knowns, seed, out).map_err(|e| e.0)?;
        if let Some(k) = out.iter().position(|v| !v.is_finite()) {
            let name = self.variable(unknowns[k]).map_or("?", |v| v.name);
            return Err(format!("the model computed the derivative of {name} = {} (unknowns[{k}])", Num(out[k])));
        }
        Ok(())
    }

    /// GetDirectionalDerivative: `sensitivity` = J `seed` (J: d unknowns / d knowns).
    pub fn directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        sensitivity: &mut [f64],
    ) -> Body<()> {
        self.check_partials(unknowns, knowns, seed, ("nKnowns", knowns.len()))?;
        if sensitivity.len() != unknowns.len() {
            return Err(format!("nSensitivity = {}, but nUnknowns = {}", sensitivity.len(), unknowns.len()));
        }
        if unknowns.is_empty() {
            return Ok(());
        }
        self.partials(unknowns, knowns, seed, sensitivity)
    }

    /// GetAdjointDerivative (FMI 3.0): `sensitivity` = J^T `seed`, one directional derivative per
    /// known (a unit seed), the unknowns taken in chunks of a stack buffer.
    pub fn adjoint_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        seed: &[f64],
        sensitivity: &mut [f64],
    ) -> Body<()> {
        self.check_partials(unknowns, knowns, seed, ("nUnknowns", unknowns.len()))?;
        if sensitivity.len() != knowns.len() {
            return Err(format!("nSensitivity = {}, but nKnowns = {}", sensitivity.len(), knowns.len()));
        }
        let mut column = [0.0; CHUNK];
        for (j, &known) in knowns.iter().enumerate() {
            let mut sum = 0.0;
            for (rows, seeds) in unknowns.chunks(CHUNK).zip(seed.chunks(CHUNK)) {
                let col = &mut column[..rows.len()];
                self.partials(rows, &[known], &[1.0], col)?;
                sum += seeds.iter().zip(col.iter()).map(|(s, c)| s * c).sum::<f64>();
            }
            if !sum.is_finite() {
                return Err(format!("the adjoint derivative for knowns[{j}] = {known} overflows: {}", Num(sum)));
            }
            sensitivity[j] = sum;
        }
        Ok(())
    }
}
