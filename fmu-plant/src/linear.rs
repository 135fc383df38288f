//! The linear 8-state model of report §2.2, eqs. (12)–(21), stepped by the
//! exact zero-order-hold discretization (exact for any step, even with the
//! stiff ~1000 rad/s mode).

use nalgebra::{SMatrix, SVector};

pub use crane_model::StateSpace;

use crate::parameters::Parameters;

pub type State = SVector<f64, 8>;

/// `x[k+1] = Ad x[k] + Bd (u, f)[k]` for inputs held over a step of length h.
#[derive(Clone, Debug, PartialEq)]
pub struct Zoh {
    pub h: f64,
    pub ad: SMatrix<f64, 8, 8>,
    pub bd: SMatrix<f64, 8, 2>,
}

impl Zoh {
    /// exp([[A, B], [0, 0]] h) = [[Ad, Bd], [0, I]], computed with the
    /// pressures in MPa (the similarity S⁻¹ M S, S = diag(1, 1, 1, 1, 1e6,
    /// 1e6, 1, …)): in SI units M spans ~1e-2…1e10 and the Padé
    /// approximation of `exp` loses about six digits (1e-6 relative error
    /// in the outputs at h = 10 ms); scaled, it is exact to ~1e-12.
    pub fn new(ss: &StateSpace, h: f64) -> Self {
        const PRESSURE_SCALE: f64 = 1e6;
        let s = |i: usize| {
            if i == 4 || i == 5 {
                PRESSURE_SCALE
            } else {
                1.0
            }
        };
        let mut m = SMatrix::<f64, 10, 10>::zeros();
        m.fixed_view_mut::<8, 8>(0, 0).copy_from(&(ss.a * h));
        m.fixed_view_mut::<8, 2>(0, 8).copy_from(&(ss.b * h));
        let scaled = SMatrix::<f64, 10, 10>::from_fn(|i, j| m[(i, j)] * s(j) / s(i)).exp();
        let e = SMatrix::<f64, 10, 10>::from_fn(|i, j| scaled[(i, j)] * s(i) / s(j));
        Zoh {
            h,
            ad: e.fixed_view::<8, 8>(0, 0).into(),
            bd: e.fixed_view::<8, 2>(0, 8).into(),
        }
    }
}

/// The linear plant: its model, the discretization cached for the last step
/// size, and the state.
#[derive(Clone, Debug)]
pub struct LinearPlant {
    pub ss: StateSpace,
    zoh: Option<Zoh>,
    pub x: State,
}

impl LinearPlant {
    /// At rest at xp0 with the spring relaxed (xL = xP) and pressures at the operating point.
    pub fn new(p: &Parameters) -> Self {
        let mut x = State::zeros();
        x[0] = p.xp0;
        x[2] = p.xp0;
        LinearPlant {
            ss: StateSpace::new(p),
            zoh: None,
            x,
        }
    }

    /// New parameters, same state; the discretization is recomputed at the next step.
    pub fn retune(&mut self, p: &Parameters) {
        self.ss = StateSpace::new(p);
        self.zoh = None;
    }

    pub fn step(&mut self, u: f64, f: f64, h: f64) {
        if self.zoh.as_ref().is_none_or(|z| z.h != h) {
            self.zoh = Some(Zoh::new(&self.ss, h));
        }
        let z = self.zoh.as_ref().expect("just computed");
        self.x = z.ad * self.x + z.bd * SVector::<f64, 2>::new(u, f);
    }

    /// y = C x + Df f: (xP, pLe, aL) (19).
    pub fn measurements(&self, f: f64) -> SVector<f64, 3> {
        self.ss.c * self.x + self.ss.df * f
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::default_parameters;

    #[test]
    fn zoh_of_one_step_equals_two_half_steps() {
        let ss = StateSpace::new(&default_parameters());
        let (one, half) = (Zoh::new(&ss, 2e-3), Zoh::new(&ss, 1e-3));
        let ad2 = half.ad * half.ad;
        let bd2 = half.ad * half.bd + half.bd;
        assert!((one.ad - ad2).norm() <= 1e-12 * one.ad.norm());
        assert!((one.bd - bd2).norm() <= 1e-12 * one.bd.norm());
    }

    #[test]
    fn steady_velocity_is_kx() {
        // docs/model.md §1.5: Kx = Kq (A1 + A2) / (A1² + A2² + Kc Bp); reach it after 5 s of u = 1.
        let p = default_parameters();
        let kx = p.kq * (p.a1 + p.a2) / (p.a1 * p.a1 + p.a2 * p.a2 + p.kc * p.bp);
        let mut plant = LinearPlant::new(&p);
        for _ in 0..5000 {
            plant.step(1.0, 0.0, 1e-3);
        }
        assert!(
            (plant.x[1] - kx).abs() < 1e-6 * kx,
            "{} vs {kx}",
            plant.x[1]
        );
    }
}
