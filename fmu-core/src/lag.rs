//! A first-order lag `T y' = u - y` (exact solution known) as a `Model`:
//! the test model of this crate's tests and of the `fmi3` crate's, so both
//! boundaries are checked on the same model. Not part of any FMU.

use modeldesc::{Causality, DefaultExperiment, DependencyKind, ModelDescription, Variable as V};

use crate::model::{Experiment, Model, StepFailure};
use crate::snapshot::{StateReader, StateWriter};
use crate::values::Values;

modeldesc::variables! {
    u = 0 => V::input(0.0, "1", "input");
    y = 1 => V::output("1", "output");
    T = 2 => V::parameter(0.5, "s", "time constant").positive().tunable();
    y0 = 3 => V::parameter(0.0, "1", "initial output").range(-10.0, 10.0);
    on = 4 => V::boolean(Causality::Input, Some(true), "input on");
    // exp(u) feeds through from u, and overflows for u > 709.
    expu = 5 => V::output("1", "exp(u)").feeds_through(&[("u", DependencyKind::Dependent)]);
}

pub struct Lag {
    t: f64,
    y: f64,
}

impl Model for Lag {
    fn description() -> ModelDescription {
        ModelDescription {
            model_identifier: "Lag",
            description: "first-order lag",
            version: "1",
            variables: variables(),
            log_categories: crate::LOG_CATEGORIES,
            default_experiment: DefaultExperiment {
                start_time: 0.0,
                stop_time: 1.0,
                tolerance: 1e-6,
                step_size: 0.1,
            },
            documentation: "",
        }
    }

    fn new(values: &Values, _: &Experiment) -> Result<Self, String> {
        let y = values.real(vr::y0);
        if y > 5.0 {
            return Err(format!("y0 = {y} must be <= 5 (cross-check)"));
        }
        Ok(Lag {
            t: values.real(vr::T),
            y,
        })
    }

    fn retune(&mut self, values: &Values) -> Result<(), String> {
        let t = values.real(vr::T);
        if t > 100.0 {
            return Err(format!("T = {t} must be <= 100 (cross-check)"));
        }
        self.t = t;
        Ok(())
    }

    fn do_step(&mut self, values: &Values, _t: f64, h: f64) -> Result<(), StepFailure> {
        let u = if values.boolean(vr::on) {
            values.real(vr::u)
        } else {
            0.0
        };
        if u > 1e6 {
            panic!("input too large for the test model");
        }
        if h > 1e6 {
            return Err(StepFailure::Discard(format!(
                "h = {h} is longer than the test model steps"
            )));
        }
        self.y = u + (self.y - u) * (-h / self.t).exp();
        Ok(())
    }

    fn outputs(&mut self, values: &mut Values) {
        values.set(vr::y, self.y);
        values.set(vr::expu, values.real(vr::u).exp());
    }

    fn save(&self, w: &mut StateWriter) {
        w.f64(self.y);
    }

    fn load(&mut self, r: &mut StateReader) -> Result<(), String> {
        self.y = r.f64()?;
        Ok(())
    }
}
