//! The mode switch: which control law is active (`mode`, and `t_adapt` in
//! the adaptive mode of §5), the bumpless transfer when that changes, and
//! the closed valve while an impact is latched (§7).

use crate::actuator::Command;
use crate::law::{ControlLaw, Inputs};
use crate::lqg::LqgLaw;
use crate::pid_type::PidTypeLaw;
use crate::proportional::Proportional;
use crate::settings::{Mode, Settings};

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
        }
    }

    /// The tunable parameters KP, the design, u_max and u_db.
    pub fn retune(&mut self, s: &Settings) {
        self.proportional.kp = s.kp;
        self.proportional.u_max = s.u_max;
        self.pid.design = s.design;
        self.pid.u_max = s.u_max;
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
    /// unless `impact` closes the valve.
    pub fn step(
        &mut self,
        x: &Inputs,
        t: f64,
        h: f64,
        previous: &Command,
        impact: bool,
    ) -> Command {
        for &a in self.candidates() {
            self.law(a).track(x, h);
        }
        let wanted = self.wanted(t, h);
        if wanted != self.active {
            self.law(wanted).take_over(x, previous);
            self.active = wanted;
        }
        if impact {
            Command::default()
        } else {
            self.law(self.active).step(x, h)
        }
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
            let next = laws.step(&x, k as f64 * h, h, &command, false);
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
        let stop = laws.step(&x, 0.012, h, &command, true);
        assert_eq!(stop, Command::default());
    }
}
