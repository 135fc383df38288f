//! CraneController: on-line identification (report §4) and the adaptive
//! PID-type controller with pressure feedback (report §3.2, §5) for the
//! flexible hydraulic crane of Gunnarsson & Krus, as an FMI 2.0
//! co-simulation model. The control code knows no FFI; `fmi2` supplies
//! the C ABI.
//!
//! Sampling: the control law runs once per communication step h, from the
//! inputs at the step's start t; the command it computes is the output
//! after the step (one communication step of computation delay, as a
//! sampled controller). The identification runs at its own interval T: its
//! k-th sample is taken at the communication point nearest to t0 + k T
//! (exact when h divides T; jittered by at most h/2 otherwise). A step with
//! h > T takes every identification sample due in it from the same held
//! inputs.

pub mod care;
pub mod deformation;
pub mod identification;
pub mod impact;
pub mod lqg;
pub mod pid_type;
pub mod rls;
pub mod settings;
pub mod state_variable_filter;
mod variables;
pub mod vr;

use fmi2::{Experiment, Model, StateReader, StateWriter, StepFailure, Values};
use modeldesc::{DefaultExperiment, ModelDescription};

use crate::identification::Identification;
use crate::pid_type::{Command, Feedback, Gains, PidType, deadband_compensation};
use crate::settings::{Mode, Settings};

/// Which control law produced the command.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Active {
    Proportional = 1,
    PidType = 2,
}

pub struct CraneController {
    settings: Settings,
    identification: Identification,
    pid: PidType,
    /// The last valid gains (recomputed every step from the current model).
    gains: Gains,
    active: Active,
    start_time: f64,
    /// Identification samples taken so far.
    samples: u64,
    /// Whether the command was limited since the last identification sample.
    limited_since_sample: bool,
    command: Command,
    u: f64,
}

impl CraneController {
    /// The model the PID type uses: the identified one (adaptive) or the given one.
    fn control_model(&self) -> identification::CraneModel {
        match self.settings.mode {
            Mode::Fixed => self.settings.model,
            _ => self.identification.model,
        }
    }

    fn update_gains(&mut self) {
        if let Some(g) = Gains::new(&self.control_model(), &self.settings.design) {
            self.gains = g;
        }
    }
}

impl Model for CraneController {
    fn description() -> ModelDescription {
        ModelDescription {
            model_identifier: "CraneController",
            description: "Adaptive PID-type controller with pressure feedback and on-line RLS \
                          identification for a flexible hydraulic crane (Gunnarsson & Krus, \
                          LiTH-ISY-R-1961, §3.2, §4, §5)",
            version: env!("CARGO_PKG_VERSION"),
            variables: variables::variables(),
            log_categories: fmi2::LOG_CATEGORIES,
            default_experiment: DefaultExperiment {
                start_time: 0.0,
                stop_time: 60.0,
                tolerance: 1e-6,
                step_size: 1e-3,
            },
            documentation: include_str!("documentation.html"),
        }
    }

    fn new(values: &Values, experiment: &Experiment) -> Result<Self, String> {
        let settings = Settings::from_values(values)?;
        let gains = Gains::new(&settings.model, &settings.design).ok_or_else(|| {
            "Kx, w0 and Kp1 must be > 0 to compute the gains (63)(69)".to_string()
        })?;
        let (wv, zv) = settings.valve_id;
        let identification = Identification::new(settings.rls, settings.corners, settings.model)
            .with_valve(identification::ValveModel::new(wv, zv));
        let active = match settings.mode {
            Mode::Fixed => Active::PidType,
            Mode::Adaptive if settings.t_adapt <= experiment.start_time => Active::PidType,
            _ => Active::Proportional,
        };
        Ok(CraneController {
            settings,
            identification,
            pid: PidType::default(),
            gains,
            active,
            start_time: experiment.start_time,
            samples: 0,
            limited_since_sample: false,
            command: Command {
                unlimited: 0.0,
                limited: 0.0,
                is_limited: false,
            },
            u: 0.0,
        })
    }

    fn retune(&mut self, values: &Values) -> Result<(), String> {
        let s = Settings::from_values(values)?;
        self.settings.kp = s.kp;
        self.settings.design = s.design;
        self.settings.u_max = s.u_max;
        self.settings.u_db = s.u_db;
        self.update_gains();
        Ok(())
    }

    fn do_step(&mut self, values: &Values, t: f64, h: f64) -> Result<(), StepFailure> {
        let s = &self.settings;
        let (xr, xp) = (values.real(vr::xr), values.real(vr::xp));
        let ple = values.real(vr::pLe);
        let y3 = match s.design.feedback {
            Feedback::Pressure => ple,
            Feedback::Acceleration => values.real(vr::aL),
        };
        self.update_gains();
        let g = self.gains;
        let u_max = self.settings.u_max;
        // F2 and F3 run in every mode, so a switch finds them settled.
        self.pid.filter(&g, xr, xp, y3, h);
        let wanted = match self.settings.mode {
            Mode::Proportional => Active::Proportional,
            Mode::Fixed => Active::PidType,
            Mode::Adaptive if t + 0.5 * h >= self.settings.t_adapt => Active::PidType,
            Mode::Adaptive => Active::Proportional,
        };
        if wanted == Active::PidType && self.active == Active::Proportional {
            // Bumpless: F1's integral continues the P controller's command.
            self.pid.take_over(&g, self.command.limited, u_max);
        }
        self.active = wanted;
        self.command = match self.active {
            Active::Proportional => {
                let unlimited = self.settings.kp * (xr - xp);
                let limited = unlimited.clamp(-u_max, u_max);
                Command {
                    unlimited,
                    limited,
                    is_limited: limited != unlimited,
                }
            }
            Active::PidType => self.pid.command(&g, u_max, h),
        };
        self.limited_since_sample |= self.command.is_limited;

        let s = &self.settings;
        let t_sample = s.rls.sampling_interval;
        let near_end = xp < s.end_margin || xp > s.stroke - s.end_margin;
        let frozen_outside = values.boolean(vr::freeze) || !s.identify || near_end;
        while self.start_time + self.samples as f64 * t_sample <= t + 0.5 * h {
            let frozen = frozen_outside || self.limited_since_sample;
            self.identification
                .update(self.command.limited, xp, ple, frozen);
            self.limited_since_sample = false;
            self.samples += 1;
        }
        self.identification.advance_valve(self.command.limited, h);
        self.u = deadband_compensation(self.command.limited, self.settings.u_db);
        // The gain outputs follow the estimates just updated.
        self.update_gains();
        Ok(())
    }

    fn outputs(&mut self, values: &mut Values) {
        let m = self.identification.model;
        let (px, pp) = (&self.identification.position, &self.identification.pressure);
        let t = self.settings.rls.sampling_interval;
        for (r, value) in [
            (vr::u, self.u),
            (vr::u_limited, self.command.limited),
            (vr::active_mode, self.active as u8 as f64),
            (vr::Kx_hat, m.kx),
            (vr::w0_hat, m.w0),
            (vr::z0_hat, m.z0),
            (vr::Kp1_hat, m.kp1),
            (vr::Kp2_hat, m.kp2),
            (vr::lambda_x, px.forgetting_factor),
            (vr::lambda_p, pp.forgetting_factor),
            (vr::trace_Px, px.trace()),
            (vr::trace_Pp, pp.trace()),
            (vr::w_idx, px.bandwidth(t)),
            (vr::w_idp, pp.bandwidth(t)),
            (vr::K1, self.gains.k1),
            (vr::K3, self.gains.k3),
            (vr::limited, self.command.is_limited as u8 as f64),
            (vr::a_x, px.dead_zone_factor),
            (vr::a_p, pp.dead_zone_factor),
        ] {
            values.set(r, value);
        }
    }

    fn save(&self, w: &mut StateWriter) {
        w.f64s(&self.identification.save());
        w.f64s(&self.pid.save());
        let g = self.gains;
        w.f64s(&[g.k1, g.k3, g.wa, g.wi, g.w0, g.spread]);
        w.f64s(&[
            self.command.unlimited,
            self.command.limited,
            self.u,
            self.start_time,
        ]);
        w.u64(self.samples);
        w.bool(self.command.is_limited);
        w.bool(self.limited_since_sample);
        w.bool(self.active == Active::PidType);
    }

    fn load(&mut self, r: &mut StateReader) -> Result<(), String> {
        self.identification.load(&r.f64s()?)?;
        self.pid.load(&r.f64s()?)?;
        let g = r.f64s()?;
        let c = r.f64s()?;
        if g.len() != 6 || c.len() != 4 {
            return Err("CraneController state has the wrong length".into());
        }
        self.gains = Gains {
            k1: g[0],
            k3: g[1],
            wa: g[2],
            wi: g[3],
            w0: g[4],
            spread: g[5],
        };
        self.samples = r.u64()?;
        self.command = Command {
            unlimited: c[0],
            limited: c[1],
            is_limited: r.bool()?,
        };
        self.u = c[2];
        self.start_time = c[3];
        self.limited_since_sample = r.bool()?;
        self.active = if r.bool()? {
            Active::PidType
        } else {
            Active::Proportional
        };
        Ok(())
    }
}

fmi2::export_model!(CraneController);

#[cfg(test)]
mod tests {
    use super::*;

    fn values() -> Values {
        fmi2::values::Table::new(&CraneController::description()).start_values()
    }

    #[test]
    fn description_is_sound() {
        let md = CraneController::description();
        assert_eq!(md.problems(), Vec::<String>::new());
        assert_eq!(md.initial_unknowns(), md.outputs());
    }

    #[test]
    fn gain_outputs_follow_the_formulas() {
        let mut v = values();
        v.set(vr::mode, 2.0);
        let mut c = CraneController::new(&v, &Experiment::default()).unwrap();
        c.do_step(&v, 0.0, 1e-3).unwrap();
        c.outputs(&mut v);
        let k1 = 4.0 / 0.15;
        assert!((v.real(vr::K1) - k1).abs() < 1e-12);
        let k3 = 2.0 * (0.5 - 0.1) / (20.0 * k1 * 7.5e5);
        assert!((v.real(vr::K3) - k3).abs() < 1e-12 * k3);
    }

    #[test]
    fn adaptive_switches_at_t_adapt() {
        let mut v = values();
        v.set(vr::t_adapt, 0.01);
        let mut c = CraneController::new(&v, &Experiment::default()).unwrap();
        let h = 1e-3;
        for k in 0..20 {
            c.do_step(&v, k as f64 * h, h).unwrap();
            let want = if k >= 10 { 2.0 } else { 1.0 };
            c.outputs(&mut v);
            assert_eq!(v.real(vr::active_mode), want, "step {k}");
        }
    }

    #[test]
    fn refuses_inconsistent_parameters() {
        let mut v = values();
        v.set(vr::tau_id0, 0.01);
        let e = CraneController::new(&v, &Experiment::default())
            .err()
            .unwrap();
        assert!(e.contains("tau_id0"), "{e}");
        let mut v = values();
        v.set(vr::w_lp, 200.0);
        let e = CraneController::new(&v, &Experiment::default())
            .err()
            .unwrap();
        assert!(e.contains("w_lp"), "{e}");
    }
}
