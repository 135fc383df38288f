//! The closed loop's variable table, made from the two models' own tables
//! (so a variable added to either model is in the closed loop too): the
//! inputs `xr`, `f`, `freeze`, `impact_reset` and every output under their
//! own names (the LQG gains left out), every parameter as `plant.<name>` or
//! `controller.<name>`, at the model's value reference plus its side's
//! offset. Outputs depend on no input until the next step.

use fmu_controller::CraneController;
use fmu_plant::CranePlant;
use modeldesc::{Causality, Variable};

/// The model of the loop a variable belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    Plant,
    Controller,
}

/// Added to the controller's value references (the plant's stay as they
/// are); above every value reference of the plant (tested).
pub const CONTROLLER_OFFSET: u32 = 1000;

/// Outputs of the controller left out: the LQG gains (read them from
/// CraneController itself).
const HIDDEN: &[&str] = &["Lbar_", "Kbar_", "l0"];

/// The report's experiment (§5) where it differs from the models' own
/// start values: the nonlinear plant with the sensors' noise and the
/// controller's dead-band compensation. The same values as crane.scenario
/// (tested).
pub const SCENARIO: &[(&str, f64)] = &[
    ("plant.model", 2.0),
    ("plant.sigma_xp", 1e-4),
    ("plant.sigma_pLe", 5e4),
    ("plant.sigma_aL", 0.05),
    ("controller.u_db", 0.05),
];

impl Side {
    pub const BOTH: [Side; 2] = [Side::Plant, Side::Controller];

    pub fn prefix(self) -> &'static str {
        match self {
            Side::Plant => "plant",
            Side::Controller => "controller",
        }
    }

    pub fn offset(self) -> u32 {
        match self {
            Side::Plant => 0,
            Side::Controller => CONTROLLER_OFFSET,
        }
    }

    /// The model's inputs that are inputs of the closed loop (the others are
    /// the loop's connections).
    fn inputs(self) -> &'static [&'static str] {
        match self {
            Side::Plant => &["f"],
            Side::Controller => &["xr", "freeze", "impact_reset"],
        }
    }

    fn variables(self) -> Vec<Variable> {
        use fmu_core::Model;
        match self {
            Side::Plant => CranePlant::description().variables,
            Side::Controller => CraneController::description().variables,
        }
    }
}

/// A variable of the closed loop and the model's variable behind it.
pub struct Exposed {
    pub side: Side,
    pub inner: Variable,
    pub outer: Variable,
}

/// The closed loop's variables, the plant's then the controller's, each in
/// its model's order.
pub fn exposed() -> Vec<Exposed> {
    let mut out = Vec::new();
    for side in Side::BOTH {
        for inner in side.variables() {
            let name = match inner.causality {
                Causality::Parameter => format!("{}.{}", side.prefix(), inner.name),
                Causality::Input if side.inputs().contains(&&*inner.name) => inner.name.to_string(),
                Causality::Output if !HIDDEN.iter().any(|h| inner.name.starts_with(h)) => {
                    inner.name.to_string()
                }
                _ => continue,
            };
            let mut outer = inner
                .clone()
                .at(inner.value_reference + side.offset(), name);
            outer.feedthrough = &[];
            if let Some(a) = outer
                .array
                .as_mut()
                .filter(|_| inner.causality == Causality::Parameter)
            {
                a.name = format!("{}.{}", side.prefix(), a.name).into();
            }
            if let Some(&(_, start)) = SCENARIO.iter().find(|(n, _)| *n == outer.name) {
                outer.start = Some(start);
            }
            out.push(Exposed { side, inner, outer });
        }
    }
    out
}
