//! The mode switch: which control law is active (`mode`, and `t_adapt` in
//! the adaptive mode of §5), the bumpless transfer when that changes, and
//! the stop action while an impact is latched (§7, the hold): the one place
//! that decides the command.

use fmu_core::{StateReader, StateWriter};

use crate::actuator::Command;
use crate::control_model::ControlModel;
use crate::hold::{self, Hold};
use crate::law::{ControlLaw, Inputs};
use crate::lqg::LqgLaw;
use crate::pid_type::{Gains, PidTypeLaw};
use crate::proportional::Proportional;
use crate::settings::{Mode, Settings};

/// What the stop action reads in a step: whether an impact is latched,
/// the hold's sample, the controller's model and load estimate M2_hat.
#[derive(Clone, Copy, Debug)]
pub struct Stop {
    pub latched: bool,
    pub sample: hold::Sample,
    pub model: ControlModel,
    pub m2: f64,
}

/// Which control law produced the command.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Active {
    Proportional = 1,
    PidType = 2,
    Lqg = 3,
}

/// The control laws and the one active.
#[derive(Clone, Debug)]
pub struct ModeSwitch {
    mode: Mode,
    t_adapt: f64,
    pub proportional: Proportional,
    pub pid: PidTypeLaw,
    /// The LQG law exists whenever the weights give a design (its gains are
    /// outputs in every mode); it runs in LQG mode only.
    pub lqg: Option<LqgLaw>,
    pub active: Active,
    /// The stop action after an impact.
    pub hold: Hold,
    u_max: f64,
}

impl ModeSwitch {
    /// At the start time `t0`; `lqg` must exist in LQG mode.
    pub fn new(s: &Settings, pid: PidTypeLaw, lqg: Option<LqgLaw>, t0: f64) -> Self {
        let active = match s.mode {
            Mode::Lqg => Active::Lqg,
            Mode::Fixed => Active::PidType,
            Mode::Adaptive if s.t_adapt <= t0 => Active::PidType,
            _ => Active::Proportional,
        };
        ModeSwitch {
            mode: s.mode,
            t_adapt: s.t_adapt,
            proportional: Proportional {
                kp: s.kp,
                u_max: s.u_max,
            },
            pid,
            lqg,
            active,
            hold: Hold::default(),
            u_max: s.u_max,
        }
    }

    /// The tunable parameters KP, the design, u_max and u_db.
    pub fn retune(&mut self, s: &Settings) {
        self.proportional.kp = s.kp;
        self.proportional.u_max = s.u_max;
        self.pid.design = s.design;
        self.pid.u_max = s.u_max;
        self.u_max = s.u_max;
        if let Some(l) = &mut self.lqg {
            l.u_max = s.u_max;
            l.u_db = s.u_db;
        }
    }

    /// The laws the mode can switch between: they track every step.
    fn candidates(&self) -> &'static [Active] {
        match self.mode {
            Mode::Proportional => &[Active::Proportional],
            Mode::Fixed => &[Active::PidType],
            Mode::Adaptive => &[Active::Proportional, Active::PidType],
            Mode::Lqg => &[Active::Lqg],
        }
    }

    /// The law the mode asks for in the step from t.
    fn wanted(&self, t: f64, h: f64) -> Active {
        match self.mode {
            Mode::Lqg => Active::Lqg,
            Mode::Proportional => Active::Proportional,
            Mode::Fixed => Active::PidType,
            Mode::Adaptive if t + 0.5 * h >= self.t_adapt => Active::PidType,
            Mode::Adaptive => Active::Proportional,
        }
    }

    fn law(&mut self, a: Active) -> &mut dyn ControlLaw {
        match a {
            Active::Proportional => &mut self.proportional,
            Active::PidType => &mut self.pid,
            Active::Lqg => self
                .lqg
                .as_mut()
                .expect("LQG mode has a design (checked in new)"),
        }
    }

    /// The command for t + h: every candidate tracks, a law that becomes
    /// active takes over from `previous`, and the active one commands
    /// unless an impact is latched: then the hold does.
    pub fn step(&mut self, x: &Inputs, t: f64, h: f64, previous: &Command, stop: &Stop) -> Command {
        for &a in self.candidates() {
            self.law(a).track(x, h);
        }
        let wanted = self.wanted(t, h);
        if wanted != self.active {
            self.law(wanted).take_over(x, previous);
            self.active = wanted;
        }
        let held = (self.hold).step(
            stop.latched,
            &stop.sample,
            &stop.model,
            stop.m2,
            self.u_max,
            h,
        );
        if stop.latched {
            held
        } else {
            self.law(self.active).step(x, h)
        }
    }

    /// The laws' dynamic state (FMU state): the PID type's filters and
    /// gains, the active law, the LQG law's state and the hold's.
    pub fn save(&self, w: &mut StateWriter) {
        w.part("pid_type", |w| self.pid.filters.save(w));
        let g = self.pid.gains;
        w.reals("gains", &[g.k1, g.k3, g.wa, g.wi, g.w0, g.spread]);
        w.count("active", self.active as u64);
        if let Some(l) = &self.lqg {
            w.part("lqg", |w| l.state.save(w));
        }
        w.part("hold", |w| self.hold.save(w));
    }

    /// Restores `save`'s sections; the gains must be those the PID type
    /// designs from the controller's model `m`.
    pub fn load(&mut self, r: &mut StateReader, m: &ControlModel) -> Result<(), String> {
        r.part("pid_type", |r| self.pid.filters.load(r))?;
        let [k1, k3, wa, wi, w0, spread] = r.reals("gains")?;
        self.pid.gains = Gains {
            k1,
            k3,
            wa,
            wi,
            w0,
            spread,
        };
        self.pid.check_gains(m)?;
        self.active = match r.count("active")? {
            1 => Active::Proportional,
            2 => Active::PidType,
            3 if self.lqg.is_some() => Active::Lqg,
            a => {
                return Err(format!(
                    "FMU state section laws.active: {a} is no controller of this instance"
                ));
            }
        };
        if let Some(lqg) = self.lqg.as_mut() {
            r.part("lqg", |r| lqg.state.load(r))?;
        }
        r.part("hold", |r| self.hold.load(r))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::CraneController;
    use crate::pid_type::Gains;
    use crate::vr;
    use fmu_core::Model;

    /// The adaptive mode from the P controller to the PID type at t_adapt:
    /// the first PID-type command continues the last P command.
    #[test]
    fn switch_at_t_adapt_is_bumpless() {
        let mut v = fmu_core::values::Table::new(&CraneController::description()).start_values();
        v.set(vr::t_adapt, 0.01);
        let s = Settings::from_values(&v).unwrap();
        let gains = Gains::new(&s.model, &s.design).unwrap();
        let pid = PidTypeLaw::new(gains, s.design, s.u_max);
        let mut laws = ModeSwitch::new(&s, pid, None, 0.0);
        let x = Inputs {
            xr: 0.41,
            xp: 0.4,
            ple: 0.0,
            al: 0.0,
            applied: 0.0,
        };
        let h = 1e-3;
        let mut command = Command::default();
        for k in 0..12 {
            let next = laws.step(&x, k as f64 * h, h, &command, &stop(false));
            if k == 9 {
                assert_eq!(laws.active, Active::Proportional);
                assert_eq!(next, Command::limit(s.kp * (x.xr - x.xp), s.u_max));
            }
            if k == 10 {
                assert_eq!(laws.active, Active::PidType);
                assert!(
                    (next.limited - command.limited).abs() < 1e-12,
                    "{next:?} after {command:?}"
                );
            }
            command = next;
        }
        // Latched, the hold commands: it starts at the piston, at rest.
        let held = laws.step(&x, 0.012, h, &command, &stop(true));
        assert_eq!(held, Command::default());
        assert_eq!(laws.hold.xi, Some(x.xp));
        laws.step(&x, 0.013, h, &command, &stop(false));
        assert_eq!(laws.hold.xi, None, "the reset ends the hold");
    }

    fn stop(latched: bool) -> Stop {
        Stop {
            latched,
            sample: hold::Sample {
                xp: 0.4,
                ..Default::default()
            },
            model: ControlModel::NOMINAL,
            m2: 6e4,
        }
    }
}
