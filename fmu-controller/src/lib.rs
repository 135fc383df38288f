//! CraneController: on-line identification (report §4) and the adaptive
//! PID-type controller with pressure feedback (report §3.2, §5), LQG
//! (§3.1), deformation compensation (§6) and impact detection (§7) for the
//! flexible hydraulic crane of Gunnarsson & Krus, as an FMI 2.0
//! co-simulation model. The control code knows no FFI; `fmi2` supplies
//! the C ABI.
//!
//! The control laws (`law::ControlLaw`: `proportional`, `pid_type`,
//! `lqg`) turn the reference and the measurements into a valve command
//! (`actuator`); `mode_switch` picks the active one. The identifiers
//! (`identification`, with `control_model`, `valve_model`, `rls`,
//! `state_variable_filter`) estimate the model the PID type is designed
//! on; `deformation` and `impact` act on the reference and the command,
//! and `hold` is the stop action after an impact.
//!
//! Sampling: the control law runs once per communication step h, from the
//! inputs at the step's start t; the command it computes is the output
//! after the step (one communication step of computation delay, as a
//! sampled controller). The identification runs at its own interval T: its
//! k-th sample is taken at the communication point nearest to t0 + k T
//! (exact when h divides T; jittered by at most h/2 otherwise). A step with
//! h > T takes every identification sample due in it from the same held
//! inputs.

pub mod actuator;
pub mod care;
pub mod control_model;
pub mod deformation;
pub mod hold;
pub mod identification;
pub mod impact;
pub mod law;
pub mod load;
pub mod lqg;
pub mod mode_switch;
pub mod pid_type;
pub mod proportional;
pub mod rls;
pub mod sample_mean;
pub mod sampler;
pub mod settings;
pub mod state_variable_filter;
pub mod valve_model;
pub mod variables;

pub use variables::vr;

use fmu_core::{Experiment, Model, StateReader, StateWriter, StepFailure, Values};
use modeldesc::{DefaultExperiment, ModelDescription};

use crate::actuator::{Command, deadband_compensation};
use crate::deformation::Deformation;
use crate::identification::Identification;
use crate::impact::ImpactDetector;
use crate::law::Inputs;
use crate::lqg::LqgLaw;
use crate::mode_switch::{ModeSwitch, Stop};
use crate::pid_type::{Gains, PidTypeLaw};
use crate::settings::{Mode, Settings};

/// The default experiment's step size (s): the step the LQG observer's
/// discretization is made for at ExitInitializationMode.
pub const DEFAULT_STEP_SIZE: f64 = 1e-3;

pub struct CraneController {
    settings: Settings,
    identification: Identification,
    /// The control laws and which one is active.
    laws: ModeSwitch,
    /// Whether the command was limited since the last identification sample.
    limited_since_sample: bool,
    command: Command,
    u: f64,
    /// Deformation compensation (§6): G_xp identifier and Δx̂.
    deformation: Deformation,
    /// What the compensation adds to the reference (m) and the force estimate (N).
    deformation_hat: f64,
    f_hat: f64,
    impact: ImpactDetector,
}

impl CraneController {
    /// The model the PID type uses: the identified one (adaptive) or the given one.
    fn control_model(&self) -> control_model::ControlModel {
        match self.settings.mode {
            Mode::Fixed => self.settings.model,
            _ => self.identification.model,
        }
    }

    fn update_gains(&mut self) {
        let m = self.control_model();
        self.laws.pid.update_gains(&m);
    }

    /// The deformation estimate (98)(114), low-passed, and the reference
    /// of the P and PID-type laws: xr + Δx̂ when the compensation is on.
    fn piston_reference(&mut self, xr: f64, ple: f64, h: f64) -> f64 {
        let s = &self.settings;
        let dx = self.deformation.estimate(ple, s.deformation.w_lp, h);
        self.deformation_hat = dx;
        self.f_hat = s.plant.a1 * self.deformation.kpx * dx;
        if s.deformation.enabled && s.mode != Mode::Lqg {
            xr + dx
        } else {
            xr
        }
    }

    /// With the §6.2 observer (LQG), its Δx̂ and f̂ replace the estimate (98).
    fn observer_deformation(&mut self) {
        if !self.settings.lqg_structure.disturbance {
            return;
        }
        if let Some(lqg) = &self.laws.lqg {
            self.deformation_hat = lqg.deformation;
            self.f_hat = lqg.force();
        }
    }

    /// The identification samples due in the step from t (every T from
    /// the start, §4), frozen while the command was limited since the last
    /// sample (`report` only), near the end strokes, with `frozen` (the input `freeze`, or
    /// in contact with an object: §7 decides whether to update) or with
    /// `identify = false`.
    fn identify(&mut self, xp: f64, ple: f64, frozen: bool, t: f64, h: f64) {
        let s = &self.settings;
        self.limited_since_sample |= self.command.is_limited;
        let near_end = xp < s.end_margin || xp > s.stroke - s.end_margin;
        let frozen_outside = frozen || !s.identify || near_end;
        self.identification.read(self.command.limited, xp, ple);
        for _ in 0..self.identification.sampler.per_step() {
            if !self.identification.sampler.due(t, h) {
                break;
            }
            let frozen = frozen_outside || self.limited_since_sample;
            // `iv` learns on through a limited command (`learns_while_limited`).
            let limited = self.limited_since_sample && !self.identification.learns_while_limited();
            self.identification
                .update(self.command.limited, xp, ple, frozen_outside || limited);
            self.deformation.identify(xp, ple, frozen);
            self.limited_since_sample = false;
            self.identification.sampler.samples += 1;
        }
    }

    /// The output: the command with the dead-band compensation added last;
    /// the identifiers' valve model sees it, and the gain outputs follow
    /// the estimates just updated.
    fn apply(&mut self, h: f64) {
        let u_db = self.settings.u_db;
        self.u = deadband_compensation(self.command.limited, u_db);
        self.identification
            .advance_valve(self.command.limited, self.u, u_db, h);
        self.update_gains();
    }

    /// L̄, l0 and K̄ (36)(39) in SI units as outputs (0 without a design).
    fn lqg_gain_outputs(&self, values: &mut Values) {
        let (lg, l0v, kg, fg) = match self.laws.lqg.as_ref().map(|law| &law.design) {
            Some(d) => (d.l_si(), d.l0_si(), d.kbar_si(), d.kbar_f_si()),
            None => ([0.0; 9], 0.0, [[0.0; 3]; 9], [0.0; 3]),
        };
        // The families Lbar_<i> and Kbar_<row>_<measurement>, row-major.
        for (i, l) in (vr::Lbar..).zip(lg) {
            values.set(i, l);
        }
        for (i, k) in (vr::Kbar..).zip(kg.iter().chain([&fg]).flatten()) {
            values.set(i, *k);
        }
        values.set(vr::l0, l0v);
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
            log_categories: fmu_core::LOG_CATEGORIES,
            default_experiment: DefaultExperiment {
                start_time: 0.0,
                stop_time: 60.0,
                tolerance: 1e-6,
                step_size: DEFAULT_STEP_SIZE,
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
            .with_method(settings.method)
            .with_valve(valve_model::ValveModel::new(wv, zv))
            .with_large_command_freeze(settings.large_command.0, settings.large_command.1)
            .starting_at(experiment.start_time);
        let lqg = match lqg::Design::new(&settings.plant, &settings.weights, settings.lqg_structure)
        {
            Ok(d) => Some(LqgLaw::new(
                d,
                settings.plant,
                settings.u_max,
                settings.u_db,
            )),
            Err(e) if settings.mode == Mode::Lqg => {
                return Err(format!("LQG design (36)-(40) with Q1, Q2, R1, R2: {e}"));
            }
            Err(_) => None,
        };
        let deformation = Deformation::new(&settings.deformation, &settings.rls, &settings.plant);
        let pid = PidTypeLaw::new(gains, settings.design, settings.u_max);
        let laws = ModeSwitch::new(&settings, pid, lqg, experiment.start_time);
        let impact = ImpactDetector::new(&settings.impact);
        Ok(CraneController {
            settings,
            identification,
            laws,
            limited_since_sample: false,
            command: Command::default(),
            u: 0.0,
            deformation,
            deformation_hat: 0.0,
            f_hat: 0.0,
            impact,
        })
    }

    fn retune(&mut self, values: &Values) -> Result<(), String> {
        // Only tunable parameters can have changed since `new`.
        self.settings = Settings::from_values(values)?;
        self.laws.retune(&self.settings);
        self.update_gains();
        Ok(())
    }

    fn do_step(&mut self, values: &Values, t: f64, h: f64) -> Result<(), StepFailure> {
        (self.identification.sampler)
            .check_step(h)
            .map_err(StepFailure::Discard)?;
        let (xr, xp) = (values.real(vr::xr), values.real(vr::xp));
        let (ple, al) = (values.real(vr::pLe), values.real(vr::aL));
        // Impact detection (§7) in every mode: a latched impact hands the command to the hold.
        let (s, reset) = (&self.settings, values.boolean(vr::impact_reset));
        let impact = self.impact.step(&s.impact, &s.plant, xp, ple, al, reset, h);
        self.identification.note_reference(xr, h);
        let xr = self.piston_reference(xr, ple, h);
        let applied = self.u;
        self.update_gains();
        let inputs = Inputs {
            xr,
            xp,
            ple,
            al,
            applied,
        };
        let stop = Stop {
            latched: impact,
            sample: hold::Sample {
                xp,
                al,
                contact: self.impact.contact_force(),
                static_load: self.impact.f_static,
                noise: hold::Noise {
                    xp: self.settings.impact.sigma[0],
                    al: self.settings.impact.sigma[2],
                },
            },
            model: self.control_model(),
            m2: self.impact.load.m2,
        };
        self.command = self.laws.step(&inputs, t, h, &self.command, &stop);
        self.observer_deformation();
        self.identify(xp, ple, values.boolean(vr::freeze) || impact, t, h);
        self.apply(h);
        Ok(())
    }

    fn outputs(&mut self, values: &mut Values) {
        let m = self.identification.model;
        let (px, pp) = (&self.identification.position, &self.identification.pressure);
        let t = self.settings.rls.sampling_interval;
        for (r, value) in [
            (vr::u, self.u),
            (vr::u_limited, self.command.limited),
            (vr::active_mode, self.laws.active as u8 as f64),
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
            (vr::K1, self.laws.pid.gains.k1),
            (vr::K3, self.laws.pid.gains.k3),
            (vr::limited, self.command.is_limited as u8 as f64),
            (vr::a_x, px.dead_zone_factor),
            (vr::a_p, pp.dead_zone_factor),
            (vr::impact, self.impact.impact as u8 as f64),
            (vr::f_impact_hat, self.impact.contact_force()),
            (vr::aL_hp, self.impact.al_high_pass()),
            (vr::f_impact_threshold, self.impact.force_threshold()),
            (
                vr::f_impact_min,
                self.impact.detectable_force(&self.settings.impact),
            ),
            (vr::impact_cause, self.impact.cause as u8 as f64),
            (vr::M2_hat, self.impact.load.m2),
            (vr::M2_hat_std, self.impact.load.std()),
            (vr::deformation_hat, self.deformation_hat),
            (vr::Kpx_hat, self.deformation.kpx),
            (vr::f_hat, self.f_hat),
        ] {
            values.set(r, value);
        }
        self.lqg_gain_outputs(values);
    }

    fn save(&self, w: &mut StateWriter) {
        w.part("identification", |w| self.identification.save(w));
        w.part("laws", |w| self.laws.save(w));
        let c = self.command;
        w.reals("command", &[c.unlimited, c.limited, self.u]);
        w.flag("limited", c.is_limited);
        w.flag("limited_since_sample", self.limited_since_sample);
        w.part("deformation", |w| self.deformation.save(w));
        w.part("impact", |w| self.impact.save(w));
        w.reals("estimates", &[self.deformation_hat, self.f_hat]);
    }

    fn load(&mut self, r: &mut StateReader) -> Result<(), String> {
        r.part("identification", |r| self.identification.load(r))?;
        let model = self.control_model();
        r.part("laws", |r| self.laws.load(r, &model))?;
        let [unlimited, limited, u] = r.reals("command")?;
        self.command = Command {
            unlimited,
            limited,
            is_limited: r.flag("limited")?,
        };
        self.command.check_restored(u)?;
        self.u = u;
        self.limited_since_sample = r.flag("limited_since_sample")?;
        r.part("deformation", |r| self.deformation.load(r))?;
        let s = &self.settings.impact;
        r.part("impact", |r| self.impact.load(s, r))?;
        [self.deformation_hat, self.f_hat] = r.reals("estimates")?;
        Ok(())
    }

    fn check_restored(&self, time: f64) -> Result<(), String> {
        self.identification.sampler.check_restored(time)
    }
}

#[cfg(feature = "export")]
fmu_core::export_model!(CraneController);

#[cfg(test)]
mod tests {
    use super::*;

    fn values() -> Values {
        fmu_core::values::Table::new(&CraneController::description()).start_values()
    }

    #[test]
    fn description_is_sound() {
        let md = CraneController::description();
        assert_eq!(md.problems(), Vec::<String>::new());
        assert_eq!(md.initial_unknowns(), md.outputs());
    }

    /// `outputs` writes every output of the table, in every mode.
    #[test]
    fn outputs_write_every_output_of_the_table() {
        let md = CraneController::description();
        for mode in 1..=4 {
            let mut v = values();
            v.set(vr::mode, mode as f64);
            let mut c = CraneController::new(&v, &Experiment::default()).unwrap();
            let missed = fmu_core::values::unwritten_outputs(&md, &mut v, |v| c.outputs(v));
            assert!(missed.is_empty(), "mode {mode}: {missed:?}");
        }
    }

    /// Whatever the sample counter says, a step takes at most the samples of
    /// the longest step (a restore refuses such a counter; `identify` is
    /// bounded on its own).
    #[test]
    fn a_step_takes_a_bounded_number_of_samples() {
        let mut v = values();
        let mut c = CraneController::new(&v, &Experiment::default()).unwrap();
        c.identification.sampler.start_time = -1e9;
        c.do_step(&v, 0.0, 1e-3).unwrap();
        assert_eq!(
            c.identification.sampler.samples,
            sampler::MAX_SAMPLES_PER_STEP as u64 + 2
        );
        c.outputs(&mut v);
        assert!(v.real(vr::u).is_finite());
    }

    /// The state sections restore a controller that continues bit for bit,
    /// in every mode, with the deformation compensation on.
    #[test]
    fn saved_state_continues_bit_for_bit_in_every_mode() {
        for mode in 1..=4 {
            let mut v = values();
            v.set(vr::mode, mode as f64);
            v.set(vr::t_adapt, 0.1);
            v.set(vr::deformation_compensation, 1.0);
            let e = Experiment::default();
            let mut a = CraneController::new(&v, &e).unwrap();
            let step = |c: &mut CraneController, v: &mut Values, k: usize| {
                let t = k as f64 * 1e-3;
                v.set(vr::xr, 0.4 + 0.1 * (t * 3.0).sin());
                v.set(vr::pLe, 4e6 + 1e5 * (t * 20.0).sin());
                c.do_step(v, t, 1e-3).unwrap();
                c.outputs(v);
                v.as_slice().iter().map(|x| x.to_bits()).collect::<Vec<_>>()
            };
            for k in 0..300 {
                step(&mut a, &mut v, k);
            }
            let bytes = fmu_core::snapshot::to_bytes(|w| a.save(w));
            let mut b = CraneController::new(&v, &e).unwrap();
            fmu_core::snapshot::from_bytes(&bytes, |r| b.load(r)).unwrap();
            let mut vb = v.clone();
            for k in 300..400 {
                assert_eq!(
                    step(&mut a, &mut v, k),
                    step(&mut b, &mut vb, k),
                    "mode {mode}"
                );
            }
        }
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

    /// A reference far from the piston holds the command at its limit:
    /// the report's RLS freezes (a_t = 0, §4.5), `iv` learns on (a_t > 0).
    #[test]
    fn only_iv_learns_while_the_command_is_limited() {
        for (code, learns) in [(1.0, false), (2.0, true)] {
            let mut v = values();
            v.set(vr::identification, code);
            v.set(vr::xr, 0.9);
            v.set(vr::xp, 0.4);
            let mut c = CraneController::new(&v, &Experiment::default()).unwrap();
            let h = 1e-3;
            for k in 0..100 {
                c.do_step(&v, k as f64 * h, h).unwrap();
            }
            c.outputs(&mut v);
            assert!(v.boolean(vr::limited), "{code}");
            assert_eq!(
                v.real(vr::a_p) > 0.0,
                learns,
                "{code}: a_p {}",
                v.real(vr::a_p)
            );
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
