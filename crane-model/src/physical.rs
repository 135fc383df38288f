//! The physical parameters of the crane (docs/model.md §2), SI units.

/// The 13 physical parameters of docs/model.md §2, SI units; the names are the
/// variables' (A1 → `a1`, …).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Physical {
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
}

/// The value references of the 13 parameters in one model (each model
/// crate's `vr` constants: `crane_model::physical_vrs!()` where `vr` is
/// in scope).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PhysicalVrs {
    pub a1: u32,
    pub a2: u32,
    pub l: u32,
    pub beta: u32,
    pub m1: u32,
    pub m2: u32,
    pub k: u32,
    pub b: u32,
    pub bp: u32,
    pub kq: u32,
    pub kc: u32,
    pub wv: u32,
    pub zv: u32,
}

/// `PhysicalVrs` of the caller's `vr` module (`vr::A1`, …, `vr::zv`).
#[macro_export]
macro_rules! physical_vrs {
    () => {
        $crate::PhysicalVrs {
            a1: vr::A1,
            a2: vr::A2,
            l: vr::l,
            beta: vr::beta,
            m1: vr::M1,
            m2: vr::M2,
            k: vr::K,
            b: vr::B,
            bp: vr::Bp,
            kq: vr::Kq,
            kc: vr::Kc,
            wv: vr::wv,
            zv: vr::zv,
        }
    };
}

impl PhysicalVrs {
    /// A1 … zv at `first`, `first + 1`, …, `first + 12` (the order of
    /// `Physical`'s fields).
    pub const fn consecutive(first: u32) -> Self {
        PhysicalVrs {
            a1: first,
            a2: first + 1,
            l: first + 2,
            beta: first + 3,
            m1: first + 4,
            m2: first + 5,
            k: first + 6,
            b: first + 7,
            bp: first + 8,
            kq: first + 9,
            kc: first + 10,
            wv: first + 11,
            zv: first + 12,
        }
    }
}

impl Physical {
    /// The defaults of docs/model.md §2 (the start values of the variables).
    pub const DEFAULT: Physical = Physical {
        a1: 1.2272e-2,
        a2: 8.4234e-3,
        l: 0.80,
        beta: 1.0e9,
        m1: 100.0,
        m2: 6.0e4,
        k: 5.0e7,
        b: 1.0e5,
        bp: 5.0e3,
        kq: 1.667e-3,
        kc: 2.0e-11,
        wv: 100.0,
        zv: 0.7,
    };

    /// The parameters whose value references are `vrs`, `real(vr)` giving
    /// the value of one.
    pub fn from_values(real: impl Fn(u32) -> f64, vrs: &PhysicalVrs) -> Self {
        Physical {
            a1: real(vrs.a1),
            a2: real(vrs.a2),
            l: real(vrs.l),
            beta: real(vrs.beta),
            m1: real(vrs.m1),
            m2: real(vrs.m2),
            k: real(vrs.k),
            b: real(vrs.b),
            bp: real(vrs.bp),
            kq: real(vrs.kq),
            kc: real(vrs.kc),
            wv: real(vrs.wv),
            zv: real(vrs.zv),
        }
    }

    /// The largest |xV| the valve (10) reaches from rest for commands |u| ≤ 1:
    /// the L1 norm of its impulse response, (1 + q)/(1 − q) with
    /// q = exp(−πζv/√(1 − ζv²)) the ratio of successive overshoots (1 for
    /// ζv ≥ 1, no overshoot): 1.0093 at the default ζv = 0.7, 63.6 at 0.01.
    pub fn spool_reach(&self) -> f64 {
        let q = self.overshoot_ratio();
        (1.0 + q) / (1.0 - q)
    }

    /// The largest |ẋV| for commands |u| ≤ 1 from rest: the L1 norm of the
    /// impulse response's derivative, its total variation, twice the sum of
    /// its lobes' peaks: at most 2 ωv/(√(1 − ζv²)(1 − q)) (2 ωv for ζv ≥ 1).
    pub fn spool_rate_reach(&self) -> f64 {
        let q = self.overshoot_ratio();
        let damped = (1.0 - self.zv * self.zv).max(0.0).sqrt();
        match self.zv < 1.0 {
            true => 2.0 * self.wv / (damped * (1.0 - q)),
            false => 2.0 * self.wv,
        }
    }

    /// q = exp(−πζv/√(1 − ζv²)), the valve's ratio of successive overshoots (0 for ζv ≥ 1).
    fn overshoot_ratio(&self) -> f64 {
        match self.zv < 1.0 {
            true => (-std::f64::consts::PI * self.zv / (1.0 - self.zv * self.zv).sqrt()).exp(),
            false => 0.0,
        }
    }

    /// Chamber capacitances C1, C2 (6).
    pub fn capacitances(&self) -> (f64, f64) {
        (
            self.a1 * self.l / (2.0 * self.beta),
            self.a2 * self.l / (2.0 * self.beta),
        )
    }
}
