//! One FMU instance: the FMI semantics (state transitions, value checks,
//! stepping rules, FMU state) over a `Model`, in safe Rust. The C boundary
//! (`ffi`) turns pointers into slices and calls the `Component` methods.

use modeldesc::ModelDescription;

use crate::logger::Logger;
use crate::model::{Experiment, Model, StepFailure};
use crate::snapshot::{self, StateReader, StateWriter};
use crate::state_machine::State;
use crate::types::Status;
use crate::values::{Effect, ScalarType, Table, Values, settable};

/// A call that did not succeed: its status and what to log.
#[derive(Debug)]
pub struct Failure {
    pub status: Status,
    pub message: String,
}

impl Failure {
    /// A refused call: bad argument or value. Nothing changed.
    pub fn usage(message: impl Into<String>) -> Self {
        Failure {
            status: Status::Error,
            message: message.into(),
        }
    }
}

pub type CallResult = Result<Status, Failure>;

/// Relative tolerance on the communication point (~1e-9; README, "FMI behaviour").
const TIME_TOLERANCE: f64 = 1e-9;

/// The object-safe face of an instance that the C boundary calls.
pub trait Component: Send {
    fn state(&self) -> State;
    fn logger(&self) -> &Logger;
    fn guid(&self) -> &str;
    /// After a panic: the instance can only be freed.
    fn set_fatal(&mut self);
    fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> CallResult;
    fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> CallResult;
    fn enter_initialization_mode(&mut self) -> CallResult;
    fn exit_initialization_mode(&mut self) -> CallResult;
    fn terminate(&mut self) -> CallResult;
    fn reset(&mut self) -> CallResult;
    /// Read `vrs` of type `ty`, handing each value to `sink(i, value)`.
    fn get(&mut self, ty: ScalarType, vrs: &[u32], sink: &mut dyn FnMut(usize, f64)) -> CallResult;
    /// Set `vrs` of type `ty` to `source(i)`; all are checked before any is stored.
    fn set(&mut self, ty: ScalarType, vrs: &[u32], source: &dyn Fn(usize) -> f64) -> CallResult;
    fn do_step(&mut self, t: f64, h: f64) -> CallResult;
    /// The time of the last successful step (fmi2LastSuccessfulTime).
    fn time(&self) -> f64;
    /// The FMU state as sealed bytes.
    fn save_state(&mut self) -> Result<Vec<u8>, Failure>;
    /// Restore from sealed bytes; on any problem nothing changes.
    fn restore_state(&mut self, bytes: &[u8]) -> CallResult;
    /// Check sealed bytes (integrity, format, GUID) without applying them.
    fn check_state(&self, bytes: &[u8]) -> CallResult;
}

pub struct Instance<M: Model> {
    logger: Logger,
    guid: String,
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
            guid: md.guid(),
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

    fn variable_of(&self, ty: ScalarType, vr: u32) -> Result<&modeldesc::Variable, Failure> {
        let v = self
            .table
            .get(vr)
            .ok_or_else(|| Failure::usage(format!("unknown value reference {vr}")))?;
        if !ty.matches(&v.kind) {
            return Err(Failure::usage(format!(
                "value reference {vr} ({}) is not a {ty:?} variable ({:?})",
                v.name, v.kind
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

    fn guid(&self) -> &str {
        &self.guid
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
                "tolerance = {tol} must be a finite number > 0"
            )));
        }
        if !start.is_finite() {
            return Err(Failure::usage(format!(
                "startTime = {start} must be finite"
            )));
        }
        if let Some(stop) = stop.filter(|s| !(s.is_finite() && *s >= start)) {
            return Err(Failure::usage(format!(
                "stopTime = {stop} must be finite and >= startTime = {start}"
            )));
        }
        self.experiment = Experiment {
            tolerance,
            start_time: start,
        };
        self.stop_time = stop;
        self.time = start;
        Ok(Status::Ok)
    }

    fn enter_initialization_mode(&mut self) -> CallResult {
        self.state = State::InitializationMode;
        Ok(Status::Ok)
    }

    fn exit_initialization_mode(&mut self) -> CallResult {
        // Always rebuilt from the final parameter values.
        self.model = None;
        self.outputs_fresh = false;
        self.model()?;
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
        for &vr in vrs {
            self.variable_of(ty, vr)?;
        }
        self.refresh_outputs()?;
        for (i, &vr) in vrs.iter().enumerate() {
            sink(i, self.values.real(vr));
        }
        Ok(Status::Ok)
    }

    fn set(&mut self, ty: ScalarType, vrs: &[u32], source: &dyn Fn(usize) -> f64) -> CallResult {
        let mut retune = false;
        for (i, &vr) in vrs.iter().enumerate() {
            let v = self.variable_of(ty, vr)?;
            let effect = settable(v, self.state).map_err(Failure::usage)?;
            v.check(source(i))
                .map_err(|e| Failure::usage(format!("refused: {e}")))?;
            retune |= effect == Effect::Retune;
        }
        // Only a retune can be refused after storing, so only then keep the old values.
        let old = retune.then(|| self.values.clone());
        for (i, &vr) in vrs.iter().enumerate() {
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
            if let Err(e) = model.retune(&self.values) {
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
                "communicationStepSize = {h} must be a finite number > 0"
            )));
        }
        let tol = TIME_TOLERANCE * self.time.abs().max(1.0);
        if !t.is_finite() || (t - self.time).abs() > tol {
            return Err(Failure::usage(format!(
                "currentCommunicationPoint = {t} does not match the FMU's time {}",
                self.time
            )));
        }
        if let Some(stop) = self.stop_time.filter(|&stop| t + h > stop + tol) {
            return Err(Failure::usage(format!(
                "a step to {} would pass stopTime = {stop}",
                t + h
            )));
        }
        let model = self
            .model
            .as_mut()
            .expect("a model exists after initialization");
        match model.do_step(&self.values, t, h) {
            Ok(()) => {
                self.time = t + h;
                model.outputs(&mut self.values);
                self.outputs_fresh = true;
                // Never hand out NaN: a step that leaves the representable
                // range (absurd but finite inputs, parameters or h) is an error.
                let bad =
                    (self.table.outputs.iter()).find(|&&(vr, _)| !self.values.real(vr).is_finite());
                if let Some(&(vr, name)) = bad {
                    let message = format!(
                        "the step from t = {t} to {} gave {name} = {}: inputs, parameters or step size are \
                         beyond what the model can represent; reset or restore a saved FMU state",
                        t + h,
                        self.values.real(vr)
                    );
                    return Err(self.model_error(message));
                }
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

    fn save_state(&mut self) -> Result<Vec<u8>, Failure> {
        Ok(snapshot::seal(&self.guid, &self.payload()))
    }

    fn check_state(&self, bytes: &[u8]) -> CallResult {
        snapshot::open(&self.guid, bytes).map_err(Failure::usage)?;
        Ok(Status::Ok)
    }

    fn restore_state(&mut self, bytes: &[u8]) -> CallResult {
        let payload = snapshot::open(&self.guid, bytes).map_err(Failure::usage)?;
        let restored = (|| -> Result<_, String> {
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
            let experiment = Experiment {
                tolerance,
                start_time,
            };
            let model = if r.bool()? {
                let mut m = M::new(&values, &experiment)?;
                let mut inner = StateReader::new(r.bytes()?);
                m.load(&mut inner)?;
                inner.finish()?;
                Some(m)
            } else {
                None
            };
            r.finish()?;
            // Stepping and retuning rely on a model after initialization;
            // only hand-made bytes (with a valid checksum) can lack one.
            if model.is_none() && matches!(state, State::StepComplete | State::StepFailed) {
                return Err(format!("FMU state in mode {state:?} has no model state"));
            }
            Ok((state, time, experiment, stop_time, values, model))
        })()
        .map_err(|e| Failure::usage(format!("cannot restore FMU state: {e}")))?;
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
