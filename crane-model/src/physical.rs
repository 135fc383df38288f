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
    /// ζv ≥ 1, no overshoot): 1.096 at the default ζv = 0.7, 63.6 at 0.01.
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The valve (10), ẍ = ωv² (u − x) − 2 ζv ωv ẋ, from rest under the
    /// command that drives it hardest: u = ±1 switching where the impulse
    /// response h(T − t) changes sign (every half damped period), by RK4 at
    /// 1/2000 of a period. The largest |x| and |ẋ| reached approach the
    /// bounds from below as the run lengthens, and never pass them.
    #[test]
    fn spool_reach_is_the_bang_bang_response() {
        for zv in [0.05, 0.3, 0.7] {
            let p = Physical {
                zv,
                ..Physical::DEFAULT
            };
            let wd = p.wv * (1.0 - zv * zv).sqrt();
            let half = std::f64::consts::PI / wd;
            let (n, dt) = (40, half / 1000.0);
            let f = |x: f64, v: f64, u: f64| (v, p.wv * p.wv * (u - x) - 2.0 * zv * p.wv * v);
            let (mut x, mut v, mut top, mut rate) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
            for k in 0..n * 1000 {
                // The last half period is +1, the one before -1, ...
                let u = if (n - 1 - k / 1000) % 2 == 0 {
                    1.0
                } else {
                    -1.0
                };
                let (a1, b1) = f(x, v, u);
                let (a2, b2) = f(x + a1 * dt / 2.0, v + b1 * dt / 2.0, u);
                let (a3, b3) = f(x + a2 * dt / 2.0, v + b2 * dt / 2.0, u);
                let (a4, b4) = f(x + a3 * dt, v + b3 * dt, u);
                x += dt / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
                v += dt / 6.0 * (b1 + 2.0 * b2 + 2.0 * b3 + b4);
                top = top.max(x.abs());
                rate = rate.max(v.abs());
            }
            let (reach, rate_reach) = (p.spool_reach(), p.spool_rate_reach());
            assert!(top <= reach * (1.0 + 1e-9), "zv {zv}: {top} > {reach}");
            // Reached within 1 %: the bound is the supremum, not a loose one.
            assert!(top >= 0.99 * reach, "zv {zv}: {top} << {reach}");
            assert!(rate <= rate_reach, "zv {zv}: rate {rate} > {rate_reach}");
        }
    }
}
