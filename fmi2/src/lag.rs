//! A first-order lag `T y' = u - y` (exact solution known) as a `Model`:
//! the test model of this crate's tests and of the `fmi3` crate's, so both
//! boundaries are checked on the same model. Not part of any FMU.
#![allow(non_upper_case_globals)]

use modeldesc::{Causality, DefaultExperiment, DependencyKind, ModelDescription, Variable as V};

use crate::model::{Experiment, Model, StepFailure};
use crate::snapshot::{StateReader, StateWriter};
use crate::values::Values;

pub mod vr {
    pub const u: u32 = 0;
    pub const y: u32 = 1;
    pub const T: u32 = 2;
    pub const y0: u32 = 3;
    pub const on: u32 = 4;
    pub const expu: u32 = 5;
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
            variables: vec![
                V::input((vr::u, "u"), 0.0, "1", "input"),
                V::output((vr::y, "y"), "1", "output"),
                V::parameter((vr::T, "T"), 0.5, "s", "time constant")
                    .positive()
                    .tunable(),
                V::parameter((vr::y0, "y0"), 0.0, "1", "initial output").range(-10.0, 10.0),
                V::boolean((vr::on, "on"), Causality::Input, Some(true), "input on"),
                // exp(u) feeds through from u, and overflows for u > 709.
                V::output((vr::expu, "expu"), "1", "exp(u)")
                    .feeds_through(&[("u", DependencyKind::Dependent)]),
            ],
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
