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

use crate::deformation::Deformation;
use crate::identification::Identification;
use crate::impact::ImpactDetector;
use crate::pid_type::{
    Command, Feedback, Gains, PidType, deadband_compensation, effective_opening,
};
use crate::settings::{Mode, Settings};

/// Which control law produced the command.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Active {
    Proportional = 1,
    PidType = 2,
    Lqg = 3,
}

/// The most identification samples one communication step may take.
const MAX_SAMPLES_PER_STEP: usize = 1000;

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
    /// The LQG design and state (§3.1); the design exists whenever the
    /// weights give one, the state is used in LQG mode.
    lqg: Option<(lqg::Design, lqg::Lqg)>,
    /// Deformation compensation (§6): G_xp identifier and Δx̂.
    deformation: Deformation,
    /// What the compensation adds to the reference (m) and the force estimate (N).
    deformation_hat: f64,
    f_hat: f64,
    impact: ImpactDetector,
}

impl CraneController {
    /// The model the PID type uses: the identified one (adaptive) or the given one.
    fn control_model(&self) -> identification::CraneModel {
        match self.settings.mode {
            Mode::Fixed => self.settings.model,
            _ => self.identification.model,
        }
    }

    /// L̄, l0 and K̄ (36)(39) in SI units as outputs (0 without a design).
    fn lqg_gain_outputs(&self, values: &mut Values) {
        use vr::*;
        let lr = [
            Lbar_1, Lbar_2, Lbar_3, Lbar_4, Lbar_5, Lbar_6, Lbar_7, Lbar_8, Lbar_9,
        ];
        let kr = [
            [Kbar_1_xp, Kbar_1_pLe, Kbar_1_aL],
            [Kbar_2_xp, Kbar_2_pLe, Kbar_2_aL],
            [Kbar_3_xp, Kbar_3_pLe, Kbar_3_aL],
            [Kbar_4_xp, Kbar_4_pLe, Kbar_4_aL],
            [Kbar_5_xp, Kbar_5_pLe, Kbar_5_aL],
            [Kbar_6_xp, Kbar_6_pLe, Kbar_6_aL],
            [Kbar_7_xp, Kbar_7_pLe, Kbar_7_aL],
            [Kbar_8_xp, Kbar_8_pLe, Kbar_8_aL],
            [Kbar_9_xp, Kbar_9_pLe, Kbar_9_aL],
        ];
        let kf = [Kbar_f_xp, Kbar_f_pLe, Kbar_f_aL];
        let (lg, l0v, kg, fg) = match &self.lqg {
            Some((d, _)) => (d.l_si(), d.l0_si(), d.kbar_si(), d.kbar_f_si()),
            None => ([0.0; 9], 0.0, [[0.0; 3]; 9], [0.0; 3]),
        };
        for i in 0..9 {
            values.set(lr[i], lg[i]);
            for j in 0..3 {
                values.set(kr[i][j], kg[i][j]);
            }
        }
        for j in 0..3 {
            values.set(kf[j], fg[j]);
        }
        values.set(vr::l0, l0v);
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
            .with_valve(identification::ValveModel::new(wv, zv))
            .with_large_command_freeze(settings.large_command.0, settings.large_command.1);
        let lqg = match lqg::Design::new(&settings.plant, &settings.weights, settings.lqg_structure)
        {
            Ok(d) => {
                let n = d.n_observer();
                Some((d, lqg::Lqg::new(n)))
            }
            Err(e) if settings.mode == Mode::Lqg => {
                return Err(format!("LQG design (36)-(40) with Q1, Q2, R1, R2: {e}"));
            }
            Err(_) => None,
        };
        let deformation = Deformation::new(&settings.deformation, &settings.rls, &settings.plant);
        let active = match settings.mode {
            Mode::Lqg => Active::Lqg,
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
            command: Command::default(),
            u: 0.0,
            lqg,
            deformation,
            deformation_hat: 0.0,
            f_hat: 0.0,
            impact: ImpactDetector::default(),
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
        // A step takes every identification sample due in it: bound the work.
        let longest = MAX_SAMPLES_PER_STEP as f64 * s.rls.sampling_interval;
        if h > longest {
            return Err(StepFailure::Discard(format!(
                "communicationStepSize = {h} s is longer than the controller samples in one step \
                 ({MAX_SAMPLES_PER_STEP} identification samples of T = {} s, i.e. {longest} s); \
                 the controller is meant for steps up to about T",
                s.rls.sampling_interval
            )));
        }
        let (xr, xp) = (values.real(vr::xr), values.real(vr::xp));
        let ple = values.real(vr::pLe);
        let y3 = match s.design.feedback {
            Feedback::Pressure => ple,
            Feedback::Acceleration => values.real(vr::aL),
        };
        let al = values.real(vr::aL);
        // Impact detection (§7) in every mode: a latched impact closes the valve.
        let impact = self.impact.step(
            &s.impact,
            &s.plant,
            xp,
            ple,
            al,
            values.boolean(vr::impact_reset),
            h,
        );
        // Deformation estimate (98)(114), low-passed; added to the piston
        // reference of the P and PID-type controllers when switched on.
        let dx = self.deformation.estimate(ple, s.deformation.w_lp, h);
        self.deformation_hat = dx;
        self.f_hat = s.plant.a1 * self.deformation.kpx * dx;
        let xr_piston = if s.deformation.enabled && s.mode != Mode::Lqg {
            xr + dx
        } else {
            xr
        };
        self.update_gains();
        let g = self.gains;
        let u_max = self.settings.u_max;
        // F2 and F3 run in every mode, so a switch finds them settled.
        self.pid.filter(&g, xr_piston, xp, y3, h);
        let wanted = match self.settings.mode {
            Mode::Lqg => Active::Lqg,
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
        // A latched impact closes the valve.
        let stop = Command::default();
        self.command = match self.active {
            _ if impact && self.active != Active::Lqg => stop,
            Active::Lqg => {
                let (d, state) = self
                    .lqg
                    .as_mut()
                    .expect("LQG mode has a design (checked in new)");
                let s = &self.settings;
                let opening = effective_opening(self.u, s.u_db);
                let c = state.step(d, &s.plant, xr, [xp, ple, al], opening, u_max, h, impact);
                if s.lqg_structure.disturbance {
                    self.deformation_hat = c.deformation;
                    self.f_hat = state.force(&s.plant);
                }
                if impact {
                    stop
                } else {
                    Command {
                        unlimited: c.unlimited,
                        limited: c.limited,
                        is_limited: c.is_limited,
                    }
                }
            }
            Active::Proportional => Command::limit(self.settings.kp * (xr_piston - xp), u_max),
            Active::PidType => self.pid.command(&g, u_max, h),
        };
        self.limited_since_sample |= self.command.is_limited;

        let s = &self.settings;
        let t_sample = s.rls.sampling_interval;
        let near_end = xp < s.end_margin || xp > s.stroke - s.end_margin;
        // In contact with an object the crane is not the model being
        // identified (§7: detection decides whether to update).
        let frozen_outside = values.boolean(vr::freeze) || !s.identify || near_end || impact;
        while self.start_time + self.samples as f64 * t_sample <= t + 0.5 * h {
            let frozen = frozen_outside || self.limited_since_sample;
            self.identification
                .update(self.command.limited, xp, ple, frozen);
            self.deformation.identify(xp, ple, frozen);
            self.limited_since_sample = false;
            self.samples += 1;
        }
        self.u = deadband_compensation(self.command.limited, self.settings.u_db);
        self.identification
            .advance_valve(self.command.limited, self.u, self.settings.u_db, h);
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
            (vr::impact, self.impact.impact as u8 as f64),
            (vr::f_impact_hat, self.impact.contact_force()),
            (vr::aL_hp, self.impact.al_high_pass()),
            (vr::deformation_hat, self.deformation_hat),
            (vr::Kpx_hat, self.deformation.kpx),
            (vr::f_hat, self.f_hat),
        ] {
            values.set(r, value);
        }
        self.lqg_gain_outputs(values);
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
        w.bool(self.active == Active::Lqg);
        w.f64s(&self.lqg.as_ref().map(|(_, l)| l.save()).unwrap_or_default());
        w.f64s(&self.deformation.save());
        w.f64s(&self.impact.save());
        w.f64s(&[self.deformation_hat, self.f_hat]);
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
        if r.bool()? {
            self.active = Active::Lqg;
        }
        let l = r.f64s()?;
        match self.lqg.as_mut() {
            Some((_, state)) => state.load(&l)?,
            None if l.is_empty() => {}
            None => return Err("CraneController state has an LQG state but no LQG design".into()),
        }
        self.deformation.load(&r.f64s()?)?;
        self.impact.load(&self.settings.impact, &r.f64s()?)?;
        let e = r.f64s()?;
        if e.len() != 2 {
            return Err("CraneController state has the wrong length".into());
        }
        self.deformation_hat = e[0];
        self.f_hat = e[1];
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
