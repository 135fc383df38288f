//! CranePlant: the boom cylinder of a hydraulic crane with its flexible arm
//! (Gunnarsson & Krus, report §2), as an FMI 2.0 co-simulation model.
//! The physics knows no FFI; `fmi2` supplies the C ABI.

pub mod linear;
pub mod parameters;
mod variables;
pub mod vr;

use fmi2::{Experiment, Model, StateReader, StateWriter, StepFailure, Values};
use modeldesc::{DefaultExperiment, ModelDescription};

use crate::linear::LinearPlant;
use crate::parameters::Parameters;

pub struct CranePlant {
    plant: LinearPlant,
}

impl Model for CranePlant {
    fn description() -> ModelDescription {
        ModelDescription {
            model_identifier: "CranePlant",
            description: "Boom cylinder of a flexible hydraulic crane: valve, two chambers, piston and \
                          load on a flexible arm (Gunnarsson & Krus, LiTH-ISY-R-1961, §2)",
            version: env!("CARGO_PKG_VERSION"),
            variables: variables::variables(),
            log_categories: fmi2::LOG_CATEGORIES,
            default_experiment: DefaultExperiment {
                start_time: 0.0,
                stop_time: 10.0,
                tolerance: 1e-6,
                step_size: 1e-3,
            },
            documentation: include_str!("documentation.html"),
        }
    }

    fn new(values: &Values, _: &Experiment) -> Result<Self, String> {
        Ok(CranePlant {
            plant: LinearPlant::new(&Parameters::from_values(values)?),
        })
    }

    fn retune(&mut self, values: &Values) -> Result<(), String> {
        self.plant.retune(&Parameters::from_values(values)?);
        Ok(())
    }

    fn do_step(&mut self, values: &Values, _t: f64, h: f64) -> Result<(), StepFailure> {
        self.plant.step(values.real(vr::u), values.real(vr::f), h);
        Ok(())
    }

    fn outputs(&mut self, values: &mut Values) {
        let x = self.plant.x;
        let y = self.plant.measurements(values.real(vr::f));
        for (r, value) in [
            (vr::xp, y[0]),
            (vr::pLe, y[1]),
            (vr::aL, y[2]),
            (vr::xL, x[2]),
            (vr::vp, x[1]),
            (vr::vL, x[3]),
            (vr::p1, x[4]),
            (vr::p2, x[5]),
            (vr::xv, x[6]),
        ] {
            values.set(r, value);
        }
    }

    fn save(&self, w: &mut StateWriter) {
        w.f64s(self.plant.x.as_slice());
    }

    fn load(&mut self, r: &mut StateReader) -> Result<(), String> {
        let x = r.f64s()?;
        if x.len() != self.plant.x.len() {
            return Err(format!(
                "CranePlant state has {} entries, expected {}",
                x.len(),
                self.plant.x.len()
            ));
        }
        self.plant.x.copy_from_slice(&x);
        Ok(())
    }
}

fmi2::export_model!(CranePlant);

#[cfg(test)]
pub(crate) mod test_support {
    use super::*;

    pub fn default_values() -> Values {
        fmi2::values::Table::new(&CranePlant::description()).start_values()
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
        assert_eq!(md.outputs().len(), 9);
        assert_eq!(md.initial_unknowns(), md.outputs());
    }
}
