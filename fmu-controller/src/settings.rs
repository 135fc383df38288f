//! The controller's parameters, read from the values and checked together.

use crane_model::{Physical, PhysicalVrs};
use fmu_core::Values;
use modeldesc::Num;

use crate::control_model::ControlModel;
use crate::deformation::DeformationSettings;
use crate::identification::{FilterCorners, Method};
use crate::impact::ImpactSettings;
use crate::load::LoadSettings;
use crate::lqg::{Structure, Weights};
use crate::pid_type::{Design, Feedback};
use crate::rls::RlsSettings;
use crate::variables::{FEEDBACKS, IDENTIFICATIONS, MODES};
use crate::vr;

/// The enumeration parameter `mode` (its items: `variables::MODES`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    Proportional,
    Fixed,
    Adaptive,
    /// LQG with integral action (§3.1).
    Lqg,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    pub mode: Mode,
    pub t_adapt: f64,
    pub kp: f64,
    pub design: Design,
    pub u_max: f64,
    pub u_db: f64,
    pub stroke: f64,
    pub end_margin: f64,
    pub identify: bool,
    pub rls: RlsSettings,
    /// The pressure identifier's estimator (`identification`).
    pub method: Method,
    pub corners: FilterCorners,
    /// The identifiers' valve model (10): (ωv, ζv); ωv = 0 is off.
    pub valve_id: (f64, f64),
    /// Freeze the identification while |u| > u_id and t_id_hold after.
    pub large_command: (f64, f64),
    /// The given model: used in fixed mode, the identification's start.
    pub model: ControlModel,
    /// The plant's parameters (LQG design, force estimate, Kpx start).
    pub plant: Physical,
    pub weights: Weights,
    pub lqg_structure: Structure,
    pub deformation: DeformationSettings,
    pub impact: ImpactSettings,
}

/// The value references of the controller's copy of the plant's parameters.
pub const PHYSICAL_VRS: PhysicalVrs = crane_model::physical_vrs!();

/// The weights from the families Q1_<i>, R1_<i>, R2_<measurement>.
fn weights(v: &Values) -> Weights {
    let family = |first: u32, i: usize| v.real(first + i as u32);
    Weights {
        q1: std::array::from_fn(|i| family(vr::Q1, i)),
        q2: v.real(vr::Q2),
        r1: std::array::from_fn(|i| family(vr::R1, i)),
        r2: std::array::from_fn(|j| family(vr::R2, j)),
        r1_f: v.real(vr::R1_f),
    }
}

impl Settings {
    pub fn from_values(v: &Values) -> Result<Self, String> {
        // An enumeration's value is its item's place in the table's list.
        let item = |items: &[(&'static str, &str)], e: u32, alias: u32| {
            items[v.enumeration(e, alias) as usize - 1].0
        };
        let mode = match item(MODES, vr::mode, vr::mode_code) {
            "proportional" => Mode::Proportional,
            "fixed" => Mode::Fixed,
            "lqg" => Mode::Lqg,
            _ => Mode::Adaptive,
        };
        let feedback = match item(FEEDBACKS, vr::feedback, vr::feedback_code) {
            "acceleration" => Feedback::Acceleration,
            _ => Feedback::Pressure,
        };
        let s = Settings {
            mode,
            t_adapt: v.real(vr::t_adapt),
            kp: v.real(vr::KP),
            design: Design {
                wa: v.real(vr::wa),
                za: v.real(vr::za),
                z0e: v.real(vr::z0e),
                spread: v.real(vr::spread),
                feedback,
            },
            u_max: v.real(vr::u_max),
            u_db: v.real(vr::u_db),
            stroke: v.real(vr::stroke),
            end_margin: v.real(vr::end_margin),
            identify: v.boolean(vr::identify),
            rls: RlsSettings {
                sampling_interval: v.real(vr::T),
                tau_id0: v.real(vr::tau_id0),
                x_min: v.real(vr::x_min),
            },
            method: match item(IDENTIFICATIONS, vr::identification, vr::identification_code) {
                "report" => Method::Report,
                _ => Method::Iv,
            },
            corners: FilterCorners {
                w_hp: v.real(vr::w_hp),
                w_lp: v.real(vr::w_lp),
                w_hx: v.real(vr::w_hx),
                w_lx: v.real(vr::w_lx),
            },
            valve_id: (v.real(vr::wv_id), v.real(vr::zv_id)),
            large_command: (v.real(vr::u_id), v.real(vr::t_id_hold)),
            model: ControlModel {
                kx: v.real(vr::Kx),
                w0: v.real(vr::w0),
                z0: v.real(vr::z0),
                kp1: v.real(vr::Kp1),
                kp2: v.real(vr::Kp2),
            },
            plant: Physical::from_values(|r| v.real(r), &PHYSICAL_VRS),
            weights: weights(v),
            lqg_structure: Structure {
                use_al: v.boolean(vr::lqg_aL),
                disturbance: mode == Mode::Lqg && v.boolean(vr::deformation_compensation),
            },
            deformation: DeformationSettings {
                enabled: v.boolean(vr::deformation_compensation),
                w_lp: v.real(vr::w_deformation),
                w_hd: v.real(vr::w_hd),
                w_ld: v.real(vr::w_ld),
            },
            impact: ImpactSettings {
                enabled: v.boolean(vr::impact_detection),
                w_hp: v.real(vr::w_impact),
                threshold: v.real(vr::impact_threshold),
                w_force: v.real(vr::w_force),
                w_static: v.real(vr::w_static),
                force_threshold: v.real(vr::impact_force_threshold),
                load: LoadSettings {
                    prior: v.real(vr::M2),
                    prior_std: v.real(vr::M2_prior_std),
                    min: v.real(vr::M2_min),
                    max: v.real(vr::M2_max),
                    memory: v.real(vr::M2_memory),
                },
                sigma: [
                    v.real(vr::impact_sigma_xp),
                    v.real(vr::impact_sigma_pLe),
                    v.real(vr::impact_sigma_aL),
                ],
            },
        };
        s.impact.load.check()?;
        let t = s.rls.sampling_interval;
        if t >= s.rls.tau_id0 {
            return Err(format!(
                "tau_id0 = {} is out of range: must be > T = {} (lambda0 = 1 - T/tau_id0 (90))",
                Num(s.rls.tau_id0),
                Num(t)
            ));
        }
        let nyquist = std::f64::consts::PI / t;
        for (name, w) in [
            ("w_hd", s.deformation.w_hd),
            ("w_ld", s.deformation.w_ld),
            ("w_hp", s.corners.w_hp),
            ("w_lp", s.corners.w_lp),
            ("w_hx", s.corners.w_hx),
            ("w_lx", s.corners.w_lx),
        ] {
            if w >= nyquist {
                return Err(format!(
                    "{name} = {} is out of range: must be below the Nyquist frequency pi/T = {}",
                    Num(w),
                    Num(nyquist)
                ));
            }
        }
        if 2.0 * s.end_margin >= s.stroke {
            return Err(format!(
                "end_margin = {} is out of range: must be < stroke/2 = {}",
                Num(s.end_margin),
                Num(s.stroke / 2.0)
            ));
        }
        if s.deformation.w_ld <= s.deformation.w_hd {
            return Err(format!(
                "w_ld = {} is out of range: must be > w_hd = {} (the G_xp identifier's band)",
                Num(s.deformation.w_ld),
                Num(s.deformation.w_hd)
            ));
        }
        if s.design.z0e < s.model.z0 && s.mode == Mode::Fixed {
            return Err(format!(
                "z0e = {} is out of range: must be >= z0 = {} (69)",
                Num(s.design.z0e),
                Num(s.model.z0)
            ));
        }
        Ok(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmu_core::Model;

    /// Every item of each enumeration selects its own variant (a name the
    /// match does not know would fall to the default and repeat it).
    #[test]
    fn each_enumeration_item_selects_its_own_variant() {
        let table = fmu_core::values::Table::new(&crate::CraneController::description());
        let mut seen = Vec::new();
        for (i, _) in MODES.iter().enumerate() {
            let mut v = table.start_values();
            v.set(vr::mode, (i + 1) as f64);
            seen.push(Settings::from_values(&v).unwrap().mode);
        }
        assert_eq!(
            seen,
            [Mode::Proportional, Mode::Fixed, Mode::Adaptive, Mode::Lqg]
        );
        let pick = |e: u32, i: usize| {
            let mut v = table.start_values();
            v.set(e, i as f64);
            Settings::from_values(&v).unwrap()
        };
        assert_eq!(FEEDBACKS.len(), 2);
        assert_eq!(pick(vr::feedback, 1).design.feedback, Feedback::Pressure);
        assert_eq!(
            pick(vr::feedback, 2).design.feedback,
            Feedback::Acceleration
        );
        assert_eq!(IDENTIFICATIONS.len(), 2);
        assert_eq!(pick(vr::identification, 1).method, Method::Report);
        assert_eq!(pick(vr::identification, 2).method, Method::Iv);
    }
}
