//! fmi2Get/Set of Real, Integer, Boolean and String values through the
//! variable table of [`crate::variables`].

use super::instance::Instance;
use super::state_machine::{self as sm, MachineState};
use super::types::{fmi2Boolean, fmi2False, fmi2Status, fmi2True, fmi2ValueReference};
use crate::model::joint::{ELBOW_RANGE, PRONATION_RANGE};
use crate::model::{Arm, Inputs, Parameters};
use crate::variables::{self, Causality, Kind, RealAccess, Variable};

/// The range of motion a target input is clamped to by the model.
fn range_of_motion(name: &str) -> Option<(f64, f64)> {
    match name {
        "elbow.target" => Some(ELBOW_RANGE),
        "forearm.target" => Some(PRONATION_RANGE),
        _ => None,
    }
}

fn unknown(kind: &str, vr: fmi2ValueReference) -> String {
    format!("unknown {kind} value reference {vr}")
}

fn check_lengths(vr: usize, values: usize) -> Result<(), String> {
    if vr == values {
        Ok(())
    } else {
        Err(format!("{vr} value references but {values} values"))
    }
}

/// Copies of the settable values, committed only if every value is valid.
struct Pending {
    parameters: Parameters,
    inputs: Inputs,
    parameters_changed: bool,
    warnings: Vec<String>,
}

impl Instance {
    fn pending(&self) -> Pending {
        Pending {
            parameters: self.parameters.clone(),
            inputs: self.inputs,
            parameters_changed: false,
            warnings: Vec::new(),
        }
    }

    /// Rejects setting `v` in the current state.
    fn check_settable(&self, v: &Variable, pending: &mut Pending) -> Result<(), String> {
        match v.causality {
            Causality::Output => Err(format!("{} is an output and cannot be set", v.name)),
            Causality::Parameter if !sm::SET_PARAMETER.contains(&self.machine) => Err(format!(
                "parameter {} (variability fixed) cannot be set in state {}",
                v.name,
                self.machine.name()
            )),
            Causality::Parameter => {
                pending.parameters_changed = true;
                Ok(())
            }
            Causality::Input => Ok(()),
        }
    }

    /// Validates and commits the pending values, updating the model.
    fn commit(&mut self, pending: Pending, call: &str) -> Result<fmi2Status, String> {
        if pending.parameters_changed {
            pending.parameters.validate().map_err(|e| e.to_string())?;
        }
        match self.machine {
            MachineState::InitializationMode => {
                let arm = Arm::new(
                    pending.parameters.clone(),
                    pending.inputs,
                    self.experiment.start_time,
                )
                .map_err(|e| e.to_string())?;
                self.arm = Some(arm);
            }
            MachineState::StepComplete => {
                let arm = self.arm.as_mut().ok_or("the model is not initialized")?;
                arm.set_inputs(pending.inputs).map_err(|e| e.to_string())?;
            }
            _ => {}
        }
        self.parameters = pending.parameters;
        self.inputs = pending.inputs;
        for warning in &pending.warnings {
            self.logger
                .warning(fmi2Status::fmi2Warning, &format!("{call}: {warning}"));
        }
        Ok(if pending.warnings.is_empty() {
            fmi2Status::fmi2OK
        } else {
            fmi2Status::fmi2Warning
        })
    }

    pub fn get_real(&self, vr: &[fmi2ValueReference], values: &mut [f64]) -> Result<(), String> {
        self.require(sm::GET_VALUES)?;
        check_lengths(vr.len(), values.len())?;
        for (&r, value) in vr.iter().zip(values) {
            let v = variables::real(r).ok_or_else(|| unknown("Real", r))?;
            let Kind::Real { access, .. } = v.kind else {
                return Err(unknown("Real", r));
            };
            *value = match access {
                RealAccess::Parameter(get, _) => get(&self.parameters),
                RealAccess::Input(get, _) => get(&self.inputs),
                RealAccess::Output(get) => get(self.arm()?.outputs()),
                RealAccess::StateOutput(get) => get(self.arm()?.state()),
                RealAccess::MuscleOutput(get, k) => get(self.arm()?.outputs())[k],
            };
        }
        Ok(())
    }

    pub fn set_real(
        &mut self,
        vr: &[fmi2ValueReference],
        values: &[f64],
    ) -> Result<fmi2Status, String> {
        self.require(sm::SET_VALUES)?;
        check_lengths(vr.len(), values.len())?;
        let mut pending = self.pending();
        for (&r, &value) in vr.iter().zip(values) {
            let v = variables::real(r).ok_or_else(|| unknown("Real", r))?;
            self.check_settable(v, &mut pending)?;
            let Kind::Real {
                unit,
                min,
                max,
                access,
                ..
            } = v.kind
            else {
                return Err(unknown("Real", r));
            };
            let (low, high) = (min.unwrap_or(f64::MIN), max.unwrap_or(f64::MAX));
            if !(value.is_finite() && (low..=high).contains(&value)) {
                return Err(format!(
                    "{} = {value} is invalid: it must be finite and within [{low}, {high}] {unit}",
                    v.name
                ));
            }
            if let Some((from, to)) = range_of_motion(&v.name) {
                if !(from..=to).contains(&value) {
                    pending.warnings.push(format!(
                        "{} = {value} {unit} is clamped to the range of motion [{from}, {to}] {unit}",
                        v.name
                    ));
                }
            }
            match access {
                RealAccess::Parameter(_, set) => set(&mut pending.parameters, value),
                RealAccess::Input(_, set) => set(&mut pending.inputs, value),
                RealAccess::Output(_)
                | RealAccess::StateOutput(_)
                | RealAccess::MuscleOutput(..) => {
                    return Err(format!("{} is an output and cannot be set", v.name))
                }
            }
        }
        self.commit(pending, "fmi2SetReal")
    }

    pub fn get_integer(&self, vr: &[fmi2ValueReference], values: &mut [i32]) -> Result<(), String> {
        self.require(sm::GET_VALUES)?;
        check_lengths(vr.len(), values.len())?;
        for (&r, value) in vr.iter().zip(values) {
            match variables::integer(r).map(|v| v.kind) {
                Some(Kind::Enumeration(e)) => *value = (e.get)(&self.parameters),
                _ => return Err(unknown("Integer", r)),
            }
        }
        Ok(())
    }

    pub fn set_integer(
        &mut self,
        vr: &[fmi2ValueReference],
        values: &[i32],
    ) -> Result<fmi2Status, String> {
        self.require(sm::SET_VALUES)?;
        check_lengths(vr.len(), values.len())?;
        let mut pending = self.pending();
        for (&r, &value) in vr.iter().zip(values) {
            let v = variables::integer(r).ok_or_else(|| unknown("Integer", r))?;
            self.check_settable(v, &mut pending)?;
            let Kind::Enumeration(e) = v.kind else {
                return Err(unknown("Integer", r));
            };
            if !(e.set)(&mut pending.parameters, value) {
                return Err(format!(
                    "{} = {value} is not an item of the enumeration {}",
                    v.name, e.type_name
                ));
            }
        }
        self.commit(pending, "fmi2SetInteger")
    }

    pub fn get_boolean(
        &self,
        vr: &[fmi2ValueReference],
        values: &mut [fmi2Boolean],
    ) -> Result<(), String> {
        self.require(sm::GET_VALUES)?;
        check_lengths(vr.len(), values.len())?;
        for (&r, value) in vr.iter().zip(values) {
            match variables::boolean(r).map(|v| v.kind) {
                Some(Kind::Boolean(b)) => {
                    *value = if (b.get)(&self.parameters) {
                        fmi2True
                    } else {
                        fmi2False
                    }
                }
                _ => return Err(unknown("Boolean", r)),
            }
        }
        Ok(())
    }

    /// Sets Booleans; any non-zero value is true, as in C.
    pub fn set_boolean(
        &mut self,
        vr: &[fmi2ValueReference],
        values: &[fmi2Boolean],
    ) -> Result<fmi2Status, String> {
        self.require(sm::SET_VALUES)?;
        check_lengths(vr.len(), values.len())?;
        let mut pending = self.pending();
        for (&r, &value) in vr.iter().zip(values) {
            let v = variables::boolean(r).ok_or_else(|| unknown("Boolean", r))?;
            self.check_settable(v, &mut pending)?;
            let Kind::Boolean(b) = v.kind else {
                return Err(unknown("Boolean", r));
            };
            (b.set)(&mut pending.parameters, value != fmi2False);
        }
        self.commit(pending, "fmi2SetBoolean")
    }

    /// There are no String variables: only an empty request succeeds.
    pub fn check_strings(
        &self,
        allowed: &[MachineState],
        vr: &[fmi2ValueReference],
    ) -> Result<fmi2Status, String> {
        self.require(allowed)?;
        match vr.first() {
            None => Ok(fmi2Status::fmi2OK),
            Some(&r) => Err(format!(
                "{}; the model has no String variables",
                unknown("String", r)
            )),
        }
    }
}
