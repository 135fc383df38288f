//! One FMU instance: the FMI semantics (state transitions, value checks,
//! stepping rules, FMU state) over a `Model`, in safe Rust. The ABI crates
//! turn pointers into slices and call the `Component` methods.

use std::cell::OnceCell;

use modeldesc::{Causality, ModelDescription, Num};

use crate::component::{CallResult, Component, Failure};
use crate::logger::Logger;
use crate::model::{Experiment, Model, StepFailure};
use crate::snapshot::{self, StateReader, StateWriter};
use crate::state::State;
use crate::status::Status;
use crate::values::{Effect, ScalarType, Table, Values, settable};

/// Relative tolerance on the communication point (~1e-9; README, "FMI behaviour").
const TIME_TOLERANCE: f64 = 1e-9;
/// ... but at most this fraction of the step: a mismatch is time the model
/// catches up in the step (a sampled controller takes every sample due), so
/// it must stay small against h whatever the time's magnitude.
const TIME_TOLERANCE_OF_STEP: f64 = 1e-3;
/// ... and at least this many units in the last place of the time, so a
/// master's rounding of t is always tolerated.
const TIME_TOLERANCE_ULPS: f64 = 4.0;

/// The relative tolerances `fmi2SetupExperiment` accepts; beyond them the
/// tolerance is clamped with a warning. Below 1e-14 an error estimate in
/// double precision is rounding noise (and can overflow the step-size
/// control); above 0.1 it controls nothing.
pub const TOLERANCE_RANGE: (f64, f64) = (1e-14, 0.1);

/// Whether `vr` read as `ty` is FMI 3.0's independent variable `time`
/// (which the variable table does not hold: FMI 2.0 has no such variable).
fn is_time(ty: ScalarType, vr: u32) -> bool {
    ty == ScalarType::Float64 && vr == modeldesc::xml3::TIME_VALUE_REFERENCE
}

/// The spacing of doubles at `x` (unit in the last place).
fn ulp(x: f64) -> f64 {
    let a = x.abs();
    if a.is_finite() {
        f64::from_bits(a.to_bits() + 1) - a
    } else {
        f64::INFINITY
    }
}

/// How far a communication point may be from the FMU's time `time` for a
/// step of `h`.
fn time_tolerance(time: f64, h: f64) -> f64 {
    (TIME_TOLERANCE * time.abs().max(1.0))
        .min(TIME_TOLERANCE_OF_STEP * h)
        .max(TIME_TOLERANCE_ULPS * ulp(time))
}

/// What an FMU state restores: mode, time, experiment, stop time, values, model.
type Restored<M> = (State, f64, Experiment, Option<f64>, Values, Option<M>);

pub struct Instance<M: Model> {
    logger: Logger,
    /// Made on first use, for FMU states: writing the description to hash
    /// it costs more than the rest of `new`.
    guid: OnceCell<String>,
    table: Table,
    state: State,
    values: Values,
    /// Built at fmi2ExitInitializationMode (in initialization mode: on
    /// demand, to compute outputs; dropped when a value is set).
    model: Option<M>,
    /// Outputs in `values` are up to date with the state and inputs.
    outputs_fresh: bool,
    experiment: Experiment,
    stop_time: Option<f64>,
    time: f64,
}

impl<M: Model> Instance<M> {
    pub fn new(logger: Logger) -> Self {
        let md: ModelDescription = M::description();
        let table = Table::new(&md);
        Instance {
            logger,
            guid: OnceCell::new(),
            values: table.start_values(),
            table,
            state: State::Instantiated,
            model: None,
            outputs_fresh: false,
            experiment: Experiment::default(),
            stop_time: None,
            time: 0.0,
        }
    }

    /// `fmi2Instantiate`'s factory, for `ModelType`.
    pub fn boxed(logger: Logger) -> Box<dyn Component> {
        Box::new(Self::new(logger))
    }

    fn guid(&self) -> &str {
        self.guid.get_or_init(|| M::description().guid())
    }

    fn model_error(&mut self, message: String) -> Failure {
        self.state = State::Error;
        Failure {
            status: Status::Error,
            message,
        }
    }

    /// The model, built from the current values if there is none yet.
    fn model(&mut self) -> Result<&mut M, Failure> {
        if self.model.is_none() {
            let m = M::new(&self.values, &self.experiment)
                .map_err(|e| Failure::usage(format!("invalid parameters: {e}")))?;
            self.model = Some(m);
        }
        Ok(self.model.as_mut().expect("just built"))
    }

    fn refresh_outputs(&mut self) -> Result<(), Failure> {
        if !self.outputs_fresh {
            self.model()?;
            let model = self.model.as_mut().expect("built above");
            model.outputs(&mut self.values);
            self.outputs_fresh = true;
        }
        Ok(())
    }

    /// The first Real output of `values` that is not finite, as an error
    /// message naming it.
    fn non_finite_output(&self, values: &Values) -> Option<String> {
        (self.table.outputs.iter())
            .find(|&&(vr, _)| !values.real(vr).is_finite())
            .map(|(vr, name)| format!("{name} = {}", Num(values.real(*vr))))
    }

    /// Check restored values as `set` checks values.
    fn check_restored_values(&self, values: &Values) -> Result<(), String> {
        for v in &self.table.variables {
            if matches!(v.causality, Causality::Input | Causality::Parameter) {
                v.check(values.real(v.value_reference))
                    .map_err(|e| format!("FMU state holds a value a set would refuse: {e}"))?;
            }
        }
        Ok(())
    }

    /// Check the outputs a restored model gives as `get` checks them.
    fn check_restored_outputs(&self, values: &Values, model: &mut M) -> Result<(), String> {
        let mut outputs = values.clone();
        model.outputs(&mut outputs);
        if let Some(bad) = self.non_finite_output(&outputs) {
            return Err(format!("FMU state gives {bad}"));
        }
        // Integer and Boolean outputs within their types (and any output's range).
        for v in (self.table.variables.iter()).filter(|v| v.causality == Causality::Output) {
            v.check(outputs.real(v.value_reference))
                .map_err(|e| format!("FMU state gives an output a get could not return: {e}"))?;
        }
        Ok(())
    }

    /// What sealed FMU-state bytes restore, checked as `set` and `get`
    /// check values, before anything of the instance changes.
    fn decode(&self, bytes: &[u8]) -> Result<Restored<M>, Failure> {
        let payload = snapshot::open(self.guid(), bytes).map_err(Failure::usage)?;
        let decoded = || -> Result<Restored<M>, String> {
            let mut r = StateReader::new(payload);
            let state = u8::try_from(r.u64()?).ok().and_then(State::from_code);
            let state = state
                .filter(|s| *s != State::Fatal)
                .ok_or("FMU state holds an invalid mode")?;
            let time = r.f64()?;
            let start_time = r.f64()?;
            let tolerance = r.bool()?.then_some(r.f64()?);
            let stop_time = r.bool()?.then_some(r.f64()?);
            let values = self
                .values
                .from_slice(&r.f64s()?)
                .ok_or("FMU state has another number of variables")?;
            if !(time.is_finite() && start_time.is_finite()) {
                return Err("FMU state holds a non-finite time".into());
            }
            let (lo, hi) = TOLERANCE_RANGE;
            if tolerance.is_some_and(|t| !(lo..=hi).contains(&t)) {
                return Err("FMU state holds a tolerance out of range".into());
            }
            if time < start_time {
                return Err("FMU state holds a time before its start time".into());
            }
            if stop_time.is_some_and(|s| !(s.is_finite() && s >= time)) {
                return Err("FMU state holds a stop time before its time".into());
            }
            // The values as a set would check them, before a model sees them.
            self.check_restored_values(&values)?;
            let experiment = Experiment {
                tolerance,
                start_time,
            };
            let mut model = if r.bool()? {
                let mut m = M::new(&values, &experiment)?;
                let mut inner = StateReader::new(r.bytes()?);
                m.load(&mut inner)?;
                inner.finish()?;
                m.check_restored(time)?;
                Some(m)
            } else {
                None
            };
            r.finish()?;
            if let Some(m) = model.as_mut() {
                self.check_restored_outputs(&values, m)?;
            }
            // Stepping and retuning rely on a model after initialization;
            // only hand-made bytes (with a valid checksum) can lack one.
            if model.is_none() && matches!(state, State::StepComplete | State::StepFailed) {
                return Err(format!("FMU state in mode {state:?} has no model state"));
            }
            Ok((state, time, experiment, stop_time, values, model))
        };
        decoded().map_err(|e| Failure::usage(format!("cannot restore FMU state: {e}")))
    }

    fn variable_of(&self, ty: ScalarType, vr: u32) -> Result<&modeldesc::Variable, Failure> {
        if is_time(ty, vr) {
            return Err(Failure::usage(format!(
                "value reference {vr} is time, the independent variable: it cannot be set"
            )));
        }
        let v = self
            .table
            .get(vr)
            .ok_or_else(|| Failure::usage(format!("unknown value reference {vr}")))?;
        if !ty.matches(&v.kind) {
            return Err(Failure::usage(format!(
                "value reference {vr} ({}) is not a {} variable ({:?})",
                v.name,
                ty.name(),
                v.kind
            )));
        }
        Ok(v)
    }

    fn payload(&self) -> Vec<u8> {
        let mut w = StateWriter::default();
        w.u64(self.state as u64);
        w.f64(self.time);
        w.f64(self.experiment.start_time);
        w.bool(self.experiment.tolerance.is_some());
        w.f64(self.experiment.tolerance.unwrap_or(0.0));
        w.bool(self.stop_time.is_some());
        w.f64(self.stop_time.unwrap_or(0.0));
        w.f64s(self.values.as_slice());
        w.bool(self.model.is_some());
        if let Some(m) = &self.model {
            let mut inner = StateWriter::default();
            m.save(&mut inner);
            w.bytes(&inner.into_bytes());
        }
        w.into_bytes()
    }
}

impl<M: Model> Component for Instance<M> {
    fn state(&self) -> State {
        self.state
    }

    fn logger(&self) -> &Logger {
        &self.logger
    }

    fn set_fatal(&mut self) {
        self.state = State::Fatal;
    }

    fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> CallResult {
        self.logger
            .set_debug_logging(on, categories)
            .map_err(Failure::usage)?;
        Ok(Status::Ok)
    }

    fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> CallResult {
        if let Some(tol) = tolerance.filter(|t| !(t.is_finite() && *t > 0.0)) {
            return Err(Failure::usage(format!(
                "tolerance = {} must be a finite number > 0",
                Num(tol)
            )));
        }
        if !start.is_finite() {
            return Err(Failure::usage(format!(
                "startTime = {} must be finite",
                Num(start)
            )));
        }
        if let Some(stop) = stop.filter(|s| !(s.is_finite() && *s >= start)) {
            return Err(Failure::usage(format!(
                "stopTime = {} must be finite and >= startTime = {}",
                Num(stop),
                Num(start)
            )));
        }
        let (lo, hi) = TOLERANCE_RANGE;
        let clamped = tolerance.map(|t| t.clamp(lo, hi));
        self.experiment = Experiment {
            tolerance: clamped,
            start_time: start,
        };
        self.stop_time = stop;
        self.time = start;
        // A model built before (for outputs) was built for the old experiment.
        self.model = None;
        self.outputs_fresh = false;
        match (tolerance, clamped) {
            (Some(asked), Some(used)) if asked != used => Err(Failure {
                status: Status::Warning,
                message: format!(
                    "tolerance = {} is outside [{}, {}], where a relative tolerance means \
                     something in double precision: using {}",
                    Num(asked),
                    Num(lo),
                    Num(hi),
                    Num(used)
                ),
            }),
            _ => Ok(Status::Ok),
        }
    }

    fn enter_initialization_mode(&mut self) -> CallResult {
        self.state = State::InitializationMode;
        Ok(Status::Ok)
    }

    fn exit_initialization_mode(&mut self) -> CallResult {
        // Always rebuilt from the final parameter values.
        self.model = None;
        self.outputs_fresh = false;
        self.refresh_outputs()?;
        if let Some(bad) = self.non_finite_output(&self.values) {
            self.model = None;
            self.outputs_fresh = false;
            return Err(Failure::usage(format!(
                "invalid parameters: with these parameters and inputs the initial {bad}"
            )));
        }
        self.time = self.experiment.start_time;
        self.state = State::StepComplete;
        Ok(Status::Ok)
    }

    fn terminate(&mut self) -> CallResult {
        self.state = State::Terminated;
        Ok(Status::Ok)
    }

    fn reset(&mut self) -> CallResult {
        self.values = self.table.start_values();
        self.model = None;
        self.outputs_fresh = false;
        self.experiment = Experiment::default();
        self.stop_time = None;
        self.time = 0.0;
        self.state = State::Instantiated;
        Ok(Status::Ok)
    }

    fn get(&mut self, ty: ScalarType, vrs: &[u32], sink: &mut dyn FnMut(usize, f64)) -> CallResult {
        for vr in self.table.flatten(ty, vrs).map_err(Failure::usage)? {
            if !is_time(ty, vr) {
                self.variable_of(ty, vr)?;
            }
        }
        self.refresh_outputs()?;
        let vrs = self.table.flatten(ty, vrs).expect("checked above");
        let value = |vr| match is_time(ty, vr) {
            true => self.time,
            false => self.values.real(vr),
        };
        // Never hand out a non-finite number (an output the model cannot
        // represent with these parameters and inputs): nothing is written.
        if let Some(vr) = vrs.clone().find(|&vr| !value(vr).is_finite()) {
            let name = self.table.get(vr).map_or("?", |v| &v.name);
            return Err(Failure::usage(format!(
                "{name} = {} is not a finite number: the model cannot represent it with these \
                 parameters and inputs; nothing was written",
                Num(self.values.real(vr))
            )));
        }
        for (i, vr) in vrs.enumerate() {
            sink(i, value(vr));
        }
        Ok(Status::Ok)
    }

    fn set(&mut self, ty: ScalarType, vrs: &[u32], source: &dyn Fn(usize) -> f64) -> CallResult {
        let vrs = self.table.flatten(ty, vrs).map_err(Failure::usage)?;
        let mut retune = false;
        for (i, vr) in vrs.clone().enumerate() {
            let v = self.variable_of(ty, vr)?;
            let effect = settable(v, self.state).map_err(Failure::usage)?;
            v.check(source(i))
                .map_err(|e| Failure::usage(format!("refused: {e}")))?;
            retune |= effect == Effect::Retune;
        }
        // Only a retune can be refused after storing, so only then keep the old values.
        let old = retune.then(|| self.values.clone());
        for (i, vr) in vrs.enumerate() {
            self.values.set(vr, source(i));
        }
        self.outputs_fresh = false;
        if self.state != State::StepComplete {
            self.model = None;
        } else if retune {
            let model = self
                .model
                .as_mut()
                .expect("a model exists after initialization");
            let retuned = model.retune(&self.values).and_then(|()| {
                let mut probe = self.values.clone();
                model.outputs(&mut probe);
                (self.table.outputs.iter())
                    .find(|&&(vr, _)| !probe.real(vr).is_finite())
                    .map_or(Ok(()), |(vr, name)| {
                        Err(format!(
                            "with these parameters {name} = {}",
                            Num(probe.real(*vr))
                        ))
                    })
            });
            if let Err(e) = retuned {
                self.values = old.expect("kept for a retune");
                model
                    .retune(&self.values)
                    .expect("the previous parameters were accepted");
                return Err(Failure::usage(format!("refused: {e}")));
            }
        }
        Ok(Status::Ok)
    }

    fn do_step(&mut self, t: f64, h: f64) -> CallResult {
        if !(h.is_finite() && h > 0.0) {
            return Err(Failure::usage(format!(
                "communicationStepSize = {} must be a finite number > 0",
                Num(h)
            )));
        }
        let tol = time_tolerance(self.time, h);
        if !t.is_finite() || (t - self.time).abs() > tol {
            return Err(Failure::usage(format!(
                "currentCommunicationPoint = {} does not match the FMU's time {} \
                 (tolerance {} for this step)",
                Num(t),
                Num(self.time),
                Num(tol)
            )));
        }
        if !(t + h).is_finite() {
            return Err(Failure::usage(format!(
                "a step from t = {} by communicationStepSize = {} would end at an infinite time",
                Num(t),
                Num(h)
            )));
        }
        if t + h <= t {
            return Err(Failure::usage(format!(
                "communicationStepSize = {} is below the time resolution at t = {}: \
                 t + h == t, the time would not advance",
                Num(h),
                Num(t)
            )));
        }
        if let Some(stop) = self.stop_time.filter(|&stop| t + h > stop + tol) {
            return Err(Failure::usage(format!(
                "a step to {} would pass stopTime = {}",
                Num(t + h),
                Num(stop)
            )));
        }
        let model = self
            .model
            .as_mut()
            .expect("a model exists after initialization");
        match model.do_step(&self.values, t, h) {
            Ok(()) => {
                model.outputs(&mut self.values);
                self.outputs_fresh = true;
                // Never hand out NaN: a step that leaves the representable
                // range (absurd but finite inputs, parameters or h) is an error.
                if let Some(bad) = self.non_finite_output(&self.values) {
                    let message = format!(
                        "the step from t = {} to {} gave {bad}: inputs, parameters or step size are \
                         beyond what the model can represent; reset or restore a saved FMU state",
                        Num(t),
                        Num(t + h),
                    );
                    // The time stays that of the last successful step.
                    return Err(self.model_error(message));
                }
                self.time = t + h;
                Ok(Status::Ok)
            }
            Err(StepFailure::Discard(m)) => {
                self.state = State::StepFailed;
                Err(Failure {
                    status: Status::Discard,
                    message: m,
                })
            }
            Err(StepFailure::Error(m)) => Err(self.model_error(m)),
        }
    }

    fn time(&self) -> f64 {
        self.time
    }

    fn value_count(&self, ty: ScalarType, vrs: &[u32]) -> usize {
        vrs.iter().map(|&vr| self.table.size(ty, vr)).sum()
    }

    fn save_state(&mut self) -> Result<Vec<u8>, Failure> {
        Ok(snapshot::seal(self.guid(), &self.payload()))
    }

    fn check_state(&self, bytes: &[u8]) -> CallResult {
        self.decode(bytes)?;
        Ok(Status::Ok)
    }

    fn restore_state(&mut self, bytes: &[u8]) -> CallResult {
        let restored = self.decode(bytes)?;
        (
            self.state,
            self.time,
            self.experiment,
            self.stop_time,
            self.values,
            self.model,
        ) = restored;
        self.outputs_fresh = false;
        Ok(Status::Ok)
    }
}
