//! CraneClosedLoop: CranePlant and CraneController in the report's closed
//! loop (Fig. 12) as one co-simulation model, for FMI 2.0 and 3.0 alike.
//! Each model runs in an `fmu_core::Instance` of its own, called as an
//! importer calls its FMU, in the order of crane.cosim.master's Jacobi loop: at
//! every inner step of 1 ms both models' outputs are read, both are set,
//! both step. So the closed loop gives the two FMUs' results bit for bit,
//! whatever the communication step (a whole number of inner steps).

pub mod variables;

use std::cell::RefCell;

use fmu_controller::CraneController;
use fmu_core::values::ScalarType;
use fmu_core::{CallResult, Failure, Instance};
use fmu_core::{
    Component, Experiment, Logger, Model, StateReader, StateWriter, StepFailure, Values,
};
use fmu_plant::CranePlant;
use modeldesc::{Causality, DefaultExperiment, Kind, ModelDescription, Num, Variability};

use crate::variables::{CONTROLLER_OFFSET, Side, exposed};

/// The inner step [s]: the report's experiment's (crane.scenario.STEP).
pub const STEP: f64 = 1e-3;

/// A get or set of one model: its value references and the closed loop's.
struct Copy {
    side: Side,
    ty: ScalarType,
    inner: Vec<u32>,
    outer: Vec<u32>,
}

pub struct CraneClosedLoop {
    plant: RefCell<Instance<CranePlant>>,
    controller: RefCell<Instance<CraneController>>,
    start_time: f64,
    /// Inner steps since the start time.
    steps: u64,
    /// The tunable parameters: the model's value reference, the closed
    /// loop's, and the value last set on the model.
    tunables: Vec<(Side, ScalarType, u32, u32, f64)>,
    /// The outputs, per model and type.
    outputs: Vec<Copy>,
}

/// The type of the FMI 2.0 functions that get and set a variable of `kind`.
fn scalar_type(kind: &Kind) -> ScalarType {
    match kind {
        Kind::Real { .. } => ScalarType::Real,
        Kind::Integer | Kind::Enumeration { .. } => ScalarType::Integer,
        Kind::Boolean => ScalarType::Boolean,
    }
}

/// A failed call of a model as a message naming the model.
fn named(side: Side, f: Failure) -> String {
    format!("{}: {}", side.prefix(), f.message)
}

impl CraneClosedLoop {
    fn component(&mut self, side: Side) -> &mut dyn Component {
        match side {
            Side::Plant => self.plant.get_mut(),
            Side::Controller => self.controller.get_mut(),
        }
    }

    fn call(
        &mut self,
        side: Side,
        f: impl FnOnce(&mut dyn Component) -> CallResult,
    ) -> Result<(), String> {
        f(self.component(side))
            .map(|_| ())
            .map_err(|e| named(side, e))
    }

    /// One inner step from t: read both, set both, step both.
    fn inner_step(&mut self, t: f64, external: &[f64; 4]) -> Result<(), StepFailure> {
        use fmu_controller::vr as c;
        use fmu_plant::vr as p;
        let error = StepFailure::Error;
        let (plant, controller) = (self.plant.get_mut(), self.controller.get_mut());
        let mut y = [0.0; 3];
        plant
            .get(ScalarType::Real, &[p::xp, p::pLe, p::aL], &mut |i, v| {
                y[i] = v
            })
            .map_err(|e| error(named(Side::Plant, e)))?;
        let mut u = 0.0;
        controller
            .get(ScalarType::Real, &[c::u], &mut |_, v| u = v)
            .map_err(|e| error(named(Side::Controller, e)))?;
        let [xr, f, freeze, impact_reset] = *external;
        let to_controller = [xr, y[0], y[1], y[2]];
        controller
            .set(ScalarType::Real, &[c::xr, c::xp, c::pLe, c::aL], &|i| {
                to_controller[i]
            })
            .and_then(|_| {
                controller.set(ScalarType::Boolean, &[c::freeze, c::impact_reset], &|i| {
                    [freeze, impact_reset][i]
                })
            })
            .map_err(|e| error(named(Side::Controller, e)))?;
        plant
            .set(ScalarType::Real, &[p::u, p::f], &|i| [u, f][i])
            .map_err(|e| error(named(Side::Plant, e)))?;
        let failed = |side: Side, e: Failure| {
            let m = format!("{} at t = {}: {}", side.prefix(), Num(t), e.message);
            match e.status {
                fmu_core::Status::Discard => StepFailure::Discard(m),
                _ => StepFailure::Error(m),
            }
        };
        plant.do_step(t, STEP).map_err(|e| failed(Side::Plant, e))?;
        controller
            .do_step(t, STEP)
            .map_err(|e| failed(Side::Controller, e))?;
        Ok(())
    }
}

impl Model for CraneClosedLoop {
    fn description() -> ModelDescription {
        ModelDescription {
            model_identifier: "CraneClosedLoop",
            description: "CranePlant and CraneController in the closed loop of Gunnarsson & Krus \
                          (LiTH-ISY-R-1961, Fig. 12), stepped in Jacobi order at 1 ms inside",
            version: env!("CARGO_PKG_VERSION"),
            variables: exposed().into_iter().map(|e| e.outer).collect(),
            log_categories: fmu_core::LOG_CATEGORIES,
            default_experiment: DefaultExperiment {
                start_time: 0.0,
                stop_time: 60.0,
                tolerance: 1e-6,
                step_size: 0.01,
            },
            documentation: include_str!("documentation.html"),
        }
    }

    fn new(values: &Values, experiment: &Experiment) -> Result<Self, String> {
        let logger = |name| Logger::with_sink(None, name, false);
        let mut this = CraneClosedLoop {
            plant: RefCell::new(Instance::new(logger("plant"))),
            controller: RefCell::new(Instance::new(logger("controller"))),
            start_time: experiment.start_time,
            steps: 0,
            tunables: Vec::new(),
            outputs: Vec::new(),
        };
        for side in Side::BOTH {
            this.call(side, |c| {
                c.setup_experiment(experiment.tolerance, experiment.start_time, None)
            })?;
            this.call(side, |c| c.enter_initialization_mode())?;
        }
        for e in exposed() {
            let (ty, inner, outer) = (
                scalar_type(&e.inner.kind),
                e.inner.value_reference,
                e.outer.value_reference,
            );
            match e.outer.causality {
                Causality::Parameter => {
                    let value = values.real(outer);
                    this.call(e.side, |c| c.set(ty, &[inner], &|_| value))?;
                    if e.outer.variability == Variability::Tunable {
                        this.tunables.push((e.side, ty, inner, outer, value));
                    }
                }
                Causality::Output => match this
                    .outputs
                    .iter_mut()
                    .find(|o| o.side == e.side && o.ty == ty)
                {
                    Some(o) => {
                        o.inner.push(inner);
                        o.outer.push(outer);
                    }
                    None => this.outputs.push(Copy {
                        side: e.side,
                        ty,
                        inner: vec![inner],
                        outer: vec![outer],
                    }),
                },
                _ => {}
            }
        }
        for side in Side::BOTH {
            this.call(side, |c| c.exit_initialization_mode())?;
        }
        Ok(this)
    }

    fn retune(&mut self, values: &Values) -> Result<(), String> {
        for i in 0..self.tunables.len() {
            let (side, ty, inner, outer, last) = self.tunables[i];
            let value = values.real(outer);
            if value.to_bits() != last.to_bits() {
                self.call(side, |c| c.set(ty, &[inner], &|_| value))?;
                self.tunables[i].4 = value;
            }
        }
        Ok(())
    }

    fn do_step(&mut self, values: &Values, _t: f64, h: f64) -> Result<(), StepFailure> {
        use fmu_controller::vr as c;
        use fmu_plant::vr as p;
        let n = (h / STEP).round();
        if !(n >= 1.0 && (n * STEP - h).abs() <= 1e-9 * h) {
            return Err(StepFailure::Discard(format!(
                "communicationStepSize = {} is not a whole number of the inner step {} s: \
                 nothing was stepped",
                Num(h),
                Num(STEP)
            )));
        }
        let external = [
            values.real(c::xr + CONTROLLER_OFFSET),
            values.real(p::f),
            values.real(c::freeze + CONTROLLER_OFFSET),
            values.real(c::impact_reset + CONTROLLER_OFFSET),
        ];
        for _ in 0..n as u64 {
            // The inner points as crane.cosim.master counts them: start + k h.
            let t = self.start_time + self.steps as f64 * STEP;
            self.inner_step(t, &external)?;
            self.steps += 1;
        }
        Ok(())
    }

    fn outputs(&mut self, values: &mut Values) {
        let copies = std::mem::take(&mut self.outputs);
        for o in &copies {
            let got = self
                .component(o.side)
                .get(o.ty, &o.inner, &mut |i, v| values.set(o.outer[i], v));
            if got.is_err() {
                // Not finite: the closed loop's own check reports it by name.
                o.outer.iter().for_each(|&vr| values.set(vr, f64::NAN));
            }
        }
        self.outputs = copies;
    }

    fn save(&self, w: &mut StateWriter) {
        let plant = self.plant.borrow_mut().save_state().unwrap_or_default();
        let controller = self
            .controller
            .borrow_mut()
            .save_state()
            .unwrap_or_default();
        w.bytes(&plant);
        w.bytes(&controller);
        w.count("steps", self.steps);
    }

    fn load(&mut self, r: &mut StateReader) -> Result<(), String> {
        for side in Side::BOTH {
            let bytes = r.bytes()?;
            self.call(side, |c| c.restore_state(bytes))?;
        }
        // The tunables' last values are the closed loop's, as `new` set them.
        self.steps = r.count("steps")?;
        Ok(())
    }
}

fmu_core::export_model!(CraneClosedLoop);

#[cfg(test)]
mod tests;
