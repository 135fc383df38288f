//! A control law of the report (§3.1 LQG, §3.2 the PID type, the P
//! controller the identification starts under, §5): from the reference
//! and the measurements at the start t of a communication step to the
//! command for t + h.

use crate::actuator::Command;

/// What a control law sees at the start t of a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inputs {
    /// The position reference (m); in the P and PID-type modes with the
    /// deformation compensation's Δx̂ (98) added: the piston's reference.
    pub xr: f64,
    /// The measurements y = (xP, pLe, aL) (16)–(18).
    pub xp: f64,
    pub ple: f64,
    pub al: f64,
    /// The command the valve receives over [t, t + h]: the output of the
    /// last step, dead-band compensated.
    pub applied: f64,
}

pub trait ControlLaw {
    /// Every step, active or not, of every law the mode can switch to:
    /// advance what must be settled when the law takes over (F2 and F3 of
    /// the PID type, the LQG observer).
    fn track(&mut self, _x: &Inputs, _h: f64) {}

    /// The command for t + h, limited to ±u_max; only for the active law,
    /// and not while an impact holds the valve closed.
    fn step(&mut self, x: &Inputs, h: f64) -> Command;

    /// Bumpless transfer: continue from the command of the law that was
    /// active.
    fn take_over(&mut self, _x: &Inputs, _previous: &Command) {}
}
