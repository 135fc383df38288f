//! The linear 8-state model of report §2.2, eqs. (12)–(21), stepped by the
//! exact zero-order-hold discretization (exact for any step, even with the
//! stiff ~1000 rad/s mode).

use nalgebra::{SMatrix, SVector, U10};

pub use crane_model::StateSpace;
use crane_model::{Mpa, Zoh};
use fmu_core::{StateReader, StateWriter};

use crate::noise::{NoiseParameters, SensorNoise};
use crate::parameters::Parameters;
use crate::reach::{self, Reach};
use crate::variables::{F_MAX, U_MAX};

pub type State = SVector<f64, 8>;

/// The discretization of (12)–(21) for the inputs (u, f) held over a step:
/// exp([[A, B], [0, 0]] h) = [[Ad, Bd], [0, I]], taken with the pressures
/// p1, p2 in MPa (in Pa the exponential loses six digits: 1e-6 relative
/// error in the outputs at h = 10 ms).
pub fn discretization(ss: &StateSpace) -> Zoh<U10> {
    let mut ab = SMatrix::<f64, 10, 10>::zeros();
    ab.fixed_view_mut::<8, 8>(0, 0).copy_from(&ss.a);
    ab.fixed_view_mut::<8, 2>(0, 8).copy_from(&ss.b);
    Zoh::scaled(ab, |i| if i == 4 || i == 5 { Mpa::PER_PA } else { 1.0 })
}

/// The states' names, for messages.
const NAMES: [&str; 8] = ["xP", "vP", "xL", "vL", "p1", "p2", "xV", "vV"];

/// How far the positions may be from the cylinder (m): the linear model
/// has no end stops, so this is a stated ceiling, not physics.
pub const POSITION_REACH: f64 = 1e3;

/// The states the linear plant can reach (docs/model.md §10): the spool
/// and its rate within U_MAX times their reach (`spool_reach`,
/// `spool_rate_reach`), the pressure deviations within what the valve
/// gives against a blocked piston, Kq xV/Kc, plus twice the largest force
/// over A2; the positions within POSITION_REACH, the speeds within what the
/// largest forces' work over that travel gives.
fn reach(p: &Parameters) -> Reach<8> {
    let (xv, vv) = (U_MAX * p.spool_reach(), U_MAX * p.spool_rate_reach());
    let dp = p.kq * xv / p.kc + 2.0 * F_MAX / p.a2.min(p.a1);
    let force = 2.0 * F_MAX + (p.a1 + p.a2) * dp;
    let travel = 2.0 * POSITION_REACH;
    let (vp, vl) = (
        reach::speed(force, travel, p.m1),
        reach::speed(force, travel, p.m2),
    );
    let x = (-POSITION_REACH, POSITION_REACH);
    [
        x,
        (-vp, vp),
        x,
        (-vl, vl),
        (-dp, dp),
        (-dp, dp),
        (-xv, xv),
        (-vv, vv),
    ]
}

/// The linear plant: its model, the discretization cached for the last step
/// size, the state and the sensors' noise.
#[derive(Clone, Debug)]
pub struct LinearPlant {
    pub ss: StateSpace,
    /// The states it can reach, for restored states.
    reach: Reach<8>,
    zoh: Zoh<U10>,
    pub x: State,
    pub noise: SensorNoise,
}

impl LinearPlant {
    /// At rest at xp0 with the spring relaxed (xL = xP) and pressures at the operating point.
    pub fn new(p: &Parameters, noise: &NoiseParameters) -> Self {
        let mut x = State::zeros();
        x[0] = p.xp0;
        x[2] = p.xp0;
        let ss = StateSpace::new(p);
        LinearPlant {
            zoh: discretization(&ss),
            reach: reach(p),
            ss,
            x,
            noise: SensorNoise::new(noise),
        }
    }

    /// New parameters, same state; the discretization is recomputed at the next step.
    pub fn retune(&mut self, p: &Parameters, noise: &NoiseParameters) {
        self.ss = StateSpace::new(p);
        self.zoh = discretization(&self.ss);
        self.reach = reach(p);
        self.noise.retune(noise);
    }

    /// x[k+1] = Ad x[k] + Bd (u, f)[k].
    pub fn step(&mut self, u: f64, f: f64, h: f64) {
        let e = self.zoh.at(h);
        self.x = e.fixed_view::<8, 8>(0, 0) * self.x
            + e.fixed_view::<8, 2>(0, 8) * SVector::<f64, 2>::new(u, f);
        self.noise.draw();
    }

    /// y = C x + Df f: (xP, pLe, aL) (19), with the sensors' noise.
    pub fn measurements(&self, f: f64) -> [f64; 3] {
        let y = self.ss.c * self.x + self.ss.df * f;
        self.noise.apply([y[0], y[1], y[2]])
    }

    /// Everything dynamic (FMU state): x and the noise.
    pub fn save(&self, w: &mut StateWriter) {
        w.reals("x", self.x.as_slice());
        w.part("noise", |w| self.noise.save(w));
    }

    pub fn load(&mut self, r: &mut StateReader) -> Result<(), String> {
        let x: [f64; 8] = r.reals("x")?;
        reach::check("linear.x", &NAMES, &x, &self.reach)?;
        r.part("noise", |r| self.noise.load(r))?;
        self.x.copy_from_slice(&x);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::default_parameters;

    const NOISELESS: NoiseParameters = NoiseParameters {
        sigma: [0.0; 3],
        seed: 1,
    };

    #[test]
    fn zoh_of_one_step_equals_two_half_steps() {
        let z = discretization(&StateSpace::new(&default_parameters()));
        let (one, half) = (z.exponential(2e-3), z.exponential(1e-3));
        let ad = |e: &SMatrix<f64, 10, 10>| e.fixed_view::<8, 8>(0, 0).into_owned();
        let bd = |e: &SMatrix<f64, 10, 10>| e.fixed_view::<8, 2>(0, 8).into_owned();
        let ad2 = ad(&half) * ad(&half);
        let bd2 = ad(&half) * bd(&half) + bd(&half);
        assert!((ad(&one) - ad2).norm() <= 1e-12 * ad(&one).norm());
        assert!((bd(&one) - bd2).norm() <= 1e-12 * bd(&one).norm());
    }

    #[test]
    fn steady_velocity_is_kx() {
        // docs/model.md §1.5: Kx = Kq (A1 + A2) / (A1² + A2² + Kc Bp); reach it after 5 s of u = 1.
        let p = default_parameters();
        let kx = p.kq * (p.a1 + p.a2) / (p.a1 * p.a1 + p.a2 * p.a2 + p.kc * p.bp);
        let mut plant = LinearPlant::new(&p, &NOISELESS);
        for _ in 0..5000 {
            plant.step(1.0, 0.0, 1e-3);
        }
        assert!(
            (plant.x[1] - kx).abs() < 1e-6 * kx,
            "{} vs {kx}",
            plant.x[1]
        );
    }

    /// The sensors' noise on the linear variant: the set deviation on each
    /// output, the same sequence for the same seed, continued bit for bit
    /// through the FMU state.
    #[test]
    fn noise_is_seeded_and_survives_the_state() {
        let p = default_parameters();
        let noise = NoiseParameters {
            sigma: [1e-4, 5e4, 0.05],
            seed: 7,
        };
        let clean = LinearPlant::new(&p, &NOISELESS).measurements(0.0);
        let mut a = LinearPlant::new(&p, &noise);
        let mut b = LinearPlant::new(&p, &noise);
        let mut sum = [0.0; 3];
        let n = 20_000;
        for _ in 0..n {
            let (ya, yb) = (a.measurements(0.0), b.measurements(0.0));
            assert_eq!(ya, yb);
            for i in 0..3 {
                sum[i] += ((ya[i] - clean[i]) / noise.sigma[i]).powi(2);
            }
            a.step(0.0, 0.0, 1e-3);
            b.step(0.0, 0.0, 1e-3);
        }
        for s in sum {
            assert!(((s / n as f64).sqrt() - 1.0).abs() < 0.02, "{s}");
        }
        let mut c = LinearPlant::new(&p, &noise);
        let saved = fmu_core::snapshot::to_bytes(|w| a.save(w));
        fmu_core::snapshot::from_bytes(&saved, |r| c.load(r)).unwrap();
        for _ in 0..10 {
            a.step(0.1, 0.0, 1e-3);
            c.step(0.1, 0.0, 1e-3);
            assert_eq!(a.measurements(0.0), c.measurements(0.0));
        }
        let other = LinearPlant::new(&p, &NoiseParameters { seed: 8, ..noise });
        assert_ne!(
            other.measurements(0.0),
            LinearPlant::new(&p, &noise).measurements(0.0)
        );
    }
}
