//! CranePlant: the boom cylinder of a hydraulic crane with its flexible arm
//! (Gunnarsson & Krus, report §2), as an FMI 2.0 co-simulation model.
//! The physics knows no FFI; `fmi2` supplies the C ABI.

pub mod integrator;
pub mod linear;
pub mod noise;
pub mod nonlinear;
pub mod parameters;
pub mod reach;
pub mod variables;

pub use variables::vr;

use fmu_core::{Experiment, Model, StateReader, StateWriter, StepFailure, Values};
use modeldesc::{DefaultExperiment, ModelDescription};

use crate::integrator::IntegrationError;
use crate::linear::LinearPlant;
use crate::noise::NoiseParameters;
use crate::nonlinear::NonlinearPlant;
use crate::nonlinear::parameters::NonlinearParameters;
use crate::parameters::Parameters;

/// The variant the `model` parameter selects (one per instance, so the
/// variants' size difference does not matter).
#[allow(clippy::large_enum_variant)]
pub enum CranePlant {
    Linear(LinearPlant),
    Nonlinear(NonlinearPlant),
}

/// Value of the `model` enumeration for the nonlinear variant.
const NONLINEAR: i32 = 2;

impl Model for CranePlant {
    fn description() -> ModelDescription {
        ModelDescription {
            model_identifier: "CranePlant",
            description: "Boom cylinder of a flexible hydraulic crane: valve, two chambers, piston and \
                          load on a flexible arm (Gunnarsson & Krus, LiTH-ISY-R-1961, §2)",
            version: env!("CARGO_PKG_VERSION"),
            variables: variables::variables(),
            log_categories: fmu_core::LOG_CATEGORIES,
            default_experiment: DefaultExperiment {
                start_time: 0.0,
                stop_time: 10.0,
                tolerance: 1e-6,
                step_size: 1e-3,
            },
            documentation: include_str!("documentation.html"),
        }
    }

    fn new(values: &Values, experiment: &Experiment) -> Result<Self, String> {
        if values.enumeration(vr::model, vr::model_code) == NONLINEAR {
            Ok(CranePlant::Nonlinear(NonlinearPlant::new(
                &NonlinearParameters::from_values(values)?,
                values.real(vr::f),
                experiment.tolerance,
            )))
        } else {
            Ok(CranePlant::Linear(LinearPlant::new(
                &Parameters::from_values(values)?,
                &NoiseParameters::from_values(values),
            )))
        }
    }

    fn retune(&mut self, values: &Values) -> Result<(), String> {
        match self {
            CranePlant::Linear(p) => p.retune(
                &Parameters::from_values(values)?,
                &NoiseParameters::from_values(values),
            ),
            CranePlant::Nonlinear(p) => p.retune(&NonlinearParameters::from_values(values)?),
        }
        Ok(())
    }

    fn do_step(&mut self, values: &Values, t: f64, h: f64) -> Result<(), StepFailure> {
        let (u, f) = (values.real(vr::u), values.real(vr::f));
        match self {
            CranePlant::Linear(p) => p.step(u, f, h),
            CranePlant::Nonlinear(p) => p.step(u, f, t, h).map_err(|e| match e {
                IntegrationError::NotFinite { .. } => StepFailure::Error(e.to_string()),
                _ => StepFailure::Discard(e.to_string()),
            })?,
        }
        Ok(())
    }

    fn outputs(&mut self, values: &mut Values) {
        let f = values.real(vr::f);
        let out = match self {
            CranePlant::Linear(p) => {
                let (x, [xp, ple, al]) = (p.x, p.measurements(f));
                [
                    (vr::xp, xp),
                    (vr::pLe, ple),
                    (vr::aL, al),
                    (vr::xL, x[2]),
                    (vr::vp, x[1]),
                    (vr::vL, x[3]),
                    (vr::p1, x[4]),
                    (vr::p2, x[5]),
                    (vr::xv, x[6]),
                    (vr::f_contact, 0.0),
                    (vr::f_stop, 0.0),
                    (vr::n_steps, 0.0),
                    (vr::deflection, x[0] - x[2]),
                ]
            }
            CranePlant::Nonlinear(p) => {
                use nonlinear::ix;
                let ([xp, ple, al], fc) = p.measurements(f);
                let s = &p.s;
                [
                    (vr::xp, xp),
                    (vr::pLe, ple),
                    (vr::aL, al),
                    (vr::xL, s[ix::XP] + s[ix::DL]),
                    (vr::vp, s[ix::VP]),
                    (vr::vL, s[ix::VL]),
                    (vr::p1, s[ix::P1]),
                    (vr::p2, s[ix::P2]),
                    (vr::xv, nonlinear::valve::Valve::saturated(s[ix::XV])),
                    (vr::f_contact, fc.contact),
                    (vr::f_stop, fc.stop),
                    (vr::n_steps, p.n_steps as f64),
                    (vr::deflection, -s[ix::DL]),
                ]
            }
        };
        for (r, value) in out {
            values.set(r, value);
        }
    }

    fn save(&self, w: &mut StateWriter) {
        match self {
            CranePlant::Linear(p) => w.part("linear", |w| p.save(w)),
            CranePlant::Nonlinear(p) => w.part("nonlinear", |w| p.save(w)),
        }
    }

    fn load(&mut self, r: &mut StateReader) -> Result<(), String> {
        match self {
            CranePlant::Linear(p) => r.part("linear", |r| p.load(r)),
            CranePlant::Nonlinear(p) => r.part("nonlinear", |r| p.load(r)),
        }
    }

    fn check_restored(&self, time: f64) -> Result<(), String> {
        match self {
            CranePlant::Linear(_) => Ok(()),
            CranePlant::Nonlinear(p) => p.check_restored(time),
        }
    }
}

#[cfg(feature = "export")]
fmu_core::export_model!(CranePlant);

#[cfg(test)]
pub(crate) mod test_support {
    use super::*;

    pub fn default_values() -> Values {
        fmu_core::values::Table::new(&CranePlant::description()).start_values()
    }

    pub fn default_parameters() -> Parameters {
        Parameters::from_values(&default_values()).unwrap()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn description_is_sound() {
        let md = CranePlant::description();
        assert_eq!(md.problems(), Vec::<String>::new());
        assert_eq!(md.initial_unknowns(), md.outputs());
    }

    /// `outputs` writes every output of the table, in both variants.
    #[test]
    fn outputs_write_every_output_of_the_table() {
        let md = CranePlant::description();
        for variant in [1.0, 2.0] {
            let mut values = test_support::default_values();
            values.set(vr::model, variant);
            let mut plant = CranePlant::new(&values, &Experiment::default()).unwrap();
            let missed =
                fmu_core::values::unwritten_outputs(&md, &mut values, |v| plant.outputs(v));
            assert!(missed.is_empty(), "variant {variant}: {missed:?}");
        }
    }
}
