//! The nonlinear variant's parameters (docs/model.md §3) on top of the shared
//! physical ones (§2), read from the values and checked together.

use fmu_core::Values;
use modeldesc::Num;

use crate::noise::NoiseParameters;
use crate::parameters::Parameters;
use crate::vr;

#[derive(Clone, Debug, PartialEq)]
pub struct NonlinearParameters {
    pub base: Parameters,
    pub ps: f64,
    pub pt: f64,
    pub v01: f64,
    pub v02: f64,
    pub f0: f64,
    pub overlap: f64,
    pub dp_reg: f64,
    pub p_cav: f64,
    pub q_pump: f64,
    pub k_stop: f64,
    pub d_stop: f64,
    pub obstacle: bool,
    pub x_obstacle: f64,
    pub k_obstacle: f64,
    pub d_obstacle: f64,
    /// Load-holding valves fitted, and their full pilot opening.
    pub load_holding: bool,
    pub pilot_opening: f64,
    pub noise: NoiseParameters,
}

impl NonlinearParameters {
    pub fn from_values(v: &Values) -> Result<Self, String> {
        let p = NonlinearParameters {
            base: Parameters::from_values(v)?,
            ps: v.real(vr::ps),
            pt: v.real(vr::pt),
            v01: v.real(vr::V01),
            v02: v.real(vr::V02),
            f0: v.real(vr::F0),
            overlap: v.real(vr::overlap),
            dp_reg: v.real(vr::dp_reg),
            p_cav: v.real(vr::p_cav),
            q_pump: v.real(vr::q_pump),
            k_stop: v.real(vr::k_stop),
            d_stop: v.real(vr::d_stop),
            obstacle: v.boolean(vr::obstacle),
            x_obstacle: v.real(vr::x_obstacle),
            k_obstacle: v.real(vr::k_obstacle),
            d_obstacle: v.real(vr::d_obstacle),
            load_holding: v.boolean(vr::load_holding),
            pilot_opening: v.real(vr::pilot_opening),
            noise: NoiseParameters::from_values(v),
        };
        // Each value is within its own range (the variable table's, checked
        // at set); what is checked here is how they combine.
        if p.ps <= p.pt {
            return Err(format!(
                "ps = {} is out of range: must be > pt = {}",
                Num(p.ps),
                Num(p.pt)
            ));
        }
        // The cylinder must be able to hold the static load at rest (p1, p2 in [pt, ps]).
        let (a1, a2) = (p.base.a1, p.base.a2);
        let (lo, hi) = (a1 * p.pt - a2 * p.ps, a1 * p.ps - a2 * p.pt);
        if !(lo..=hi).contains(&p.f0) {
            return Err(format!(
                "F0 = {} is out of range: the cylinder holds a static load in \
                 [A1 pt - A2 ps, A1 ps - A2 pt] = [{}, {}] N",
                Num(p.f0),
                Num(lo),
                Num(hi)
            ));
        }
        Ok(p)
    }
}
