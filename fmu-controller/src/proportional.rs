//! The P controller u = KP (xr − xP) the identification starts under (§5).

use crate::actuator::Command;
use crate::law::{ControlLaw, Inputs};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Proportional {
    /// KP (per metre).
    pub kp: f64,
    pub u_max: f64,
}

impl ControlLaw for Proportional {
    fn step(&mut self, x: &Inputs, _h: f64) -> Command {
        Command::limit(self.kp * (x.xr - x.xp), self.u_max)
    }
}
