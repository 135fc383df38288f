//! The plant's physical parameters (MODEL.md §1.4), read from the values
//! and checked together.

use fmi2::Values;

use crate::vr;

#[derive(Clone, Debug, PartialEq)]
pub struct Parameters {
    pub a1: f64,
    pub a2: f64,
    pub l: f64,
    pub beta: f64,
    pub m1: f64,
    pub m2: f64,
    pub k: f64,
    pub b: f64,
    pub bp: f64,
    pub kq: f64,
    pub kc: f64,
    pub wv: f64,
    pub zv: f64,
    pub xp0: f64,
}

impl Parameters {
    /// The parameters in `v` (each already within its own range); the error
    /// names what is wrong across them.
    pub fn from_values(v: &Values) -> Result<Self, String> {
        let p = Parameters {
            a1: v.real(vr::A1),
            a2: v.real(vr::A2),
            l: v.real(vr::l),
            beta: v.real(vr::beta),
            m1: v.real(vr::M1),
            m2: v.real(vr::M2),
            k: v.real(vr::K),
            b: v.real(vr::B),
            bp: v.real(vr::Bp),
            kq: v.real(vr::Kq),
            kc: v.real(vr::Kc),
            wv: v.real(vr::wv),
            zv: v.real(vr::zv),
            xp0: v.real(vr::xp0),
        };
        if p.xp0 > p.l {
            return Err(format!(
                "xp0 = {} is out of range: must be in [0, l] = [0, {}]",
                p.xp0, p.l
            ));
        }
        Ok(p)
    }

    /// Chamber capacitances C1, C2 (6).
    pub fn capacitances(&self) -> (f64, f64) {
        (
            self.a1 * self.l / (2.0 * self.beta),
            self.a2 * self.l / (2.0 * self.beta),
        )
    }
}
