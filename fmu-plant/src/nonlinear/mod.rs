//! The nonlinear plant (docs/model.md §3): the boom cylinder of report §2.1
//! with absolute pressures, the four-edge orifice valve (7) with overlap,
//! saturation, leakage and pump saturation, chamber volumes that change with
//! the piston, end stops, a static load, an obstacle under the load and
//! optional sensor noise. Integrated by Dormand–Prince 5(4) with error control.

pub mod contact;
pub mod parameters;
pub mod valve;

use crate::integrator::{DormandPrince, IntegrationError, System};
use crate::noise::SensorNoise;
use crate::reach::{self, Reach};
use crate::variables::F_MAX;
use crane_model::Physical;
use fmu_core::{StateReader, StateWriter};

use contact::{Contact, end_stop_force};
use parameters::NonlinearParameters;
use valve::Valve;

/// Number of states.
pub const N: usize = 8;

/// Internal state s = (xP, ẋP, xL − xP, ẋL, p1, p2, xV, ẋV). The spring
/// deflection xL − xP is a state instead of xL so the error control sees it
/// at its own (millimetre) scale: the load acceleration (18) depends on it.
pub type State = [f64; N];

/// The states' names, for messages.
pub const NAMES: [&str; N] = ["xP", "vP", "xL - xP", "vL", "p1", "p2", "xV", "vV"];

/// Index of each state.
pub mod ix {
    pub const XP: usize = 0;
    pub const VP: usize = 1;
    pub const DL: usize = 2;
    pub const VL: usize = 3;
    pub const P1: usize = 4;
    pub const P2: usize = 5;
    pub const XV: usize = 6;
    pub const VV: usize = 7;
}

/// The constants of the right-hand side, derived from the parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Dynamics {
    /// The physical parameters (docs/model.md §2); Kq and Kc act through `valve`.
    pub physical: Physical,
    pub v01: f64,
    pub v02: f64,
    pub f0: f64,
    /// Cavitation pressure (Pa): see `bulk_modulus_factor`.
    pub p_cav: f64,
    pub valve: Valve,
    pub stop: Contact,
    pub obstacle: Option<(f64, Contact)>,
}

/// Cavitation: the oil's effective bulk modulus is beta · c(p) with
/// c = ε + (1 − ε)(3x² − 2x³), x = clamp(p/p_cav, 0, 1), ε = 1e-6: full
/// stiffness above p_cav, falling smoothly (C¹) toward 0 at p = 0, so a
/// chamber drawn empty stays near zero absolute pressure.
pub fn bulk_modulus_factor(p: f64, p_cav: f64) -> f64 {
    const EPS: f64 = 1e-6;
    let x = (p / p_cav).clamp(0.0, 1.0);
    EPS + (1.0 - EPS) * x * x * (3.0 - 2.0 * x)
}

/// Everything the right-hand side computes besides the derivative.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Forces {
    /// End-stop force on the piston (N, +x positive).
    pub stop: f64,
    /// Obstacle contact force on the load (N, >= 0, pushes toward +x).
    pub contact: f64,
}

impl Dynamics {
    pub fn new(p: &NonlinearParameters) -> Self {
        let b = &p.base;
        Dynamics {
            physical: b.physical,
            v01: p.v01,
            v02: p.v02,
            f0: p.f0,
            p_cav: p.p_cav,
            valve: Valve::new(p.ps, p.pt, b.kq, b.kc, p.overlap, p.dp_reg, p.q_pump)
                .with_load_holding(p.load_holding.then_some(p.pilot_opening)),
            stop: Contact {
                k: p.k_stop,
                d: p.d_stop,
            },
            obstacle: p.obstacle.then_some((
                p.x_obstacle,
                Contact {
                    k: p.k_obstacle,
                    d: p.d_obstacle,
                },
            )),
        }
    }

    /// The contact forces at state `s`.
    pub fn forces(&self, s: &State) -> Forces {
        let xl = s[ix::XP] + s[ix::DL];
        Forces {
            stop: end_stop_force(&self.stop, self.physical.l, s[ix::XP], s[ix::VP]),
            contact: self
                .obstacle
                .map_or(0.0, |(x0, c)| c.force(x0 - xl, -s[ix::VL])),
        }
    }

    /// Load acceleration ẍL from (2) with the static load and the contact.
    pub fn load_acceleration(&self, s: &State, f: f64, fc: &Forces) -> f64 {
        let ph = &self.physical;
        let spring = ph.k * s[ix::DL] + ph.b * (s[ix::VL] - s[ix::VP]);
        (-spring - f - self.f0 + fc.contact) / ph.m2
    }

    /// ṡ for command `u` and external force `f`, written into `ds`.
    pub fn rhs(&self, s: &State, u: f64, f: f64, ds: &mut State) {
        let ph = &self.physical;
        let (xp, vp, dl, vl) = (s[ix::XP], s[ix::VP], s[ix::DL], s[ix::VL]);
        let (p1, p2, xv, vv) = (s[ix::P1], s[ix::P2], s[ix::XV], s[ix::VV]);
        let fc = self.forces(s);
        let spring = ph.k * dl + ph.b * (vl - vp); // K (xL − xP) + B (ẋL − ẋP)
        // (1) with the end stops.
        ds[ix::XP] = vp;
        ds[ix::VP] = (ph.a1 * p1 - ph.a2 * p2 - ph.bp * vp + spring + fc.stop) / ph.m1;
        // (2) with the static load F0 and the obstacle.
        ds[ix::DL] = vl - vp;
        ds[ix::VL] = (-spring - f - self.f0 + fc.contact) / ph.m2;
        // (4)(5) with volumes that change with the piston (docs/model.md §3.1);
        // the stroke is clamped so a stop's penetration cannot empty a chamber.
        let x = xp.clamp(0.0, ph.l);
        let v1 = self.v01 + ph.a1 * x;
        let v2 = self.v02 + ph.a2 * (ph.l - x);
        let q = self.valve.flows(xv, p1, p2);
        let (c1, c2) = (
            bulk_modulus_factor(p1, self.p_cav),
            bulk_modulus_factor(p2, self.p_cav),
        );
        ds[ix::P1] = c1 * ph.beta / v1 * (q.q1 - ph.a1 * vp);
        ds[ix::P2] = c2 * ph.beta / v2 * (ph.a2 * vp - q.q2);
        // (10), the command limited to the valve's range |u| <= 1.
        ds[ix::XV] = vv;
        ds[ix::VV] = ph.wv * ph.wv * (u.clamp(-1.0, 1.0) - xv) - 2.0 * ph.zv * ph.wv * vv;
    }

    /// The states the plant can reach (docs/model.md §10): the largest
    /// load force is twice the static F0 + f at |f| = F_MAX (a bounce);
    /// pressures in [−ps, ps + that force / A2] (cavitation keeps an emptied
    /// chamber near 0; only the load can compress the oil beyond ps); the
    /// piston within the stroke plus the penetration that the pressures'
    /// largest force gives against k_stop; the spring's deflection within
    /// that force over K; the spool and its rate within their reach
    /// (`spool_reach`, `spool_rate_reach`); the speeds of piston and load
    /// within what that force's work over the whole travel gives.
    pub fn reach(&self) -> Reach<N> {
        let ph = &self.physical;
        let load = 2.0 * (F_MAX + self.f0.abs());
        let ps = self.valve.ps;
        let p_max = ps + load / ph.a2.min(ph.a1);
        let push = (ph.a1 + ph.a2) * p_max;
        let penetration = push / self.stop.k;
        let dl = (push + load) / ph.k;
        let (xv, vv) = (ph.spool_reach(), ph.spool_rate_reach());
        // The masses' speeds: the largest forces' work over the largest travel.
        let travel = ph.l + 2.0 * (penetration + dl);
        let (vp, vl) = (
            reach::speed(push + load, travel, ph.m1),
            reach::speed(push + load, travel, ph.m2),
        );
        let mut r = [(0.0, 0.0); N];
        r[ix::XP] = (-penetration, ph.l + penetration);
        r[ix::VP] = (-vp, vp);
        r[ix::DL] = (-dl, dl);
        r[ix::VL] = (-vl, vl);
        r[ix::VV] = (-vv, vv);
        r[ix::P1] = (-ps, p_max);
        r[ix::P2] = (-ps, p_max);
        r[ix::XV] = (-xv, xv);
        r
    }

    /// The state at rest at xP = xp0 carrying F0 + f: the spring deflected by
    /// (F0 + f)/K, and p1 + p2 = ps + pt with A1 p1 − A2 p2 = F0 + f (with
    /// the default F0 the rest point is also the leakage equilibrium).
    pub fn rest(&self, xp0: f64, f: f64) -> State {
        let ph = &self.physical;
        let load = self.f0 + f;
        let sum = self.valve.ps + self.valve.pt;
        let p1 = (load + ph.a2 * sum) / (ph.a1 + ph.a2);
        let mut s = [0.0; N];
        s[ix::XP] = xp0;
        s[ix::DL] = -load / ph.k;
        s[ix::P1] = p1;
        s[ix::P2] = sum - p1;
        s
    }
}

/// The system the integrator sees: the dynamics with the inputs held.
struct Held<'a> {
    dynamics: &'a Dynamics,
    u: f64,
    f: f64,
}

impl System<N> for Held<'_> {
    fn rhs(&self, s: &State, ds: &mut State) {
        self.dynamics.rhs(s, self.u, self.f, ds);
    }
}

/// The default relative tolerance when fmi2SetupExperiment defines none.
pub const DEFAULT_TOLERANCE: f64 = 1e-6;

/// The nonlinear plant: dynamics, state, integrator, noise.
#[derive(Clone, Debug)]
pub struct NonlinearPlant {
    pub dynamics: Dynamics,
    pub s: State,
    pub integrator: DormandPrince<N>,
    /// Accepted internal steps of the last step.
    pub n_steps: usize,
    /// The sensors' noise (docs/model.md §3.5).
    pub noise: SensorNoise,
}

impl NonlinearPlant {
    pub fn new(p: &NonlinearParameters, f: f64, tolerance: Option<f64>) -> Self {
        let dynamics = Dynamics::new(p);
        let s = dynamics.rest(p.base.xp0, f);
        let rtol = tolerance.unwrap_or(DEFAULT_TOLERANCE);
        // Absolute tolerances: rtol times a small fraction of each state's scale.
        let atol = [
            1e-3, // xP (m)
            1e-3, // ẋP (m/s)
            1e-5, // xL − xP (m)
            1e-3, // ẋL (m/s)
            1e3,  // p1 (Pa)
            1e3,  // p2 (Pa)
            1e-3, // xV
            1e-1, // ẋV (1/s)
        ]
        .map(|a| a * rtol);
        NonlinearPlant {
            dynamics,
            s,
            integrator: DormandPrince::new(rtol, atol),
            n_steps: 0,
            noise: SensorNoise::new(&p.noise),
        }
    }

    /// New parameters (a tunable one changed), same state.
    pub fn retune(&mut self, p: &NonlinearParameters) {
        self.dynamics = Dynamics::new(p);
        self.noise.retune(&p.noise);
    }

    /// After a restore at time `t`: the integrator's memory fits it.
    pub fn check_restored(&self, t: f64) -> Result<(), String> {
        DormandPrince::<N>::check_memory(self.integrator.memory(), t)
            .map_err(|e| format!("FMU state section nonlinear.integrator: {e}"))
    }

    /// Advance over `h` with u and f held. On failure the state is that of
    /// the start of the step.
    pub fn step(&mut self, u: f64, f: f64, t: f64, h: f64) -> Result<(), IntegrationError> {
        let start = self.s;
        let memory = self.integrator.memory();
        let held = Held {
            dynamics: &self.dynamics,
            u,
            f,
        };
        let r = self.integrator.step(&held, &mut self.s, t, h);
        self.n_steps = self.integrator.accepted;
        if r.is_err() {
            self.s = start;
            self.integrator.set_memory(memory);
            return r;
        }
        self.noise.draw();
        Ok(())
    }

    /// (xP, pLe, aL) (16)–(18) with the sensor noise, and the contact forces.
    pub fn measurements(&self, f: f64) -> ([f64; 3], Forces) {
        let d = &self.dynamics;
        let s = &self.s;
        let fc = d.forces(s);
        let y = [
            s[ix::XP],
            s[ix::P1] - d.physical.a2 / d.physical.a1 * s[ix::P2],
            d.load_acceleration(s, f, &fc),
        ];
        (self.noise.apply(y), fc)
    }

    /// Everything dynamic (FMU state): the state, the integrator's step
    /// memory, the step count and the noise.
    pub fn save(&self, w: &mut StateWriter) {
        w.reals("s", &self.s);
        w.reals("integrator", &self.integrator.memory());
        w.count("n_steps", self.n_steps as u64);
        w.part("noise", |w| self.noise.save(w));
    }

    pub fn load(&mut self, r: &mut StateReader) -> Result<(), String> {
        let s: [f64; N] = r.reals("s")?;
        reach::check("nonlinear.s", &NAMES, &s, &self.dynamics.reach())?;
        let memory: [f64; 2] = r.reals("integrator")?;
        // The time is checked with it by `check_restored`; here at t = 0.
        DormandPrince::<N>::check_memory(memory, 0.0)
            .map_err(|e| format!("FMU state section integrator: {e}"))?;
        let n_steps = r.count("n_steps")?;
        if n_steps > self.integrator.max_steps as u64 {
            return Err(format!(
                "FMU state section n_steps: {n_steps} is more than the {} steps a step may take",
                self.integrator.max_steps
            ));
        }
        let mut noise = self.noise.clone();
        r.part("noise", |r| noise.load(r))?;
        self.s.copy_from_slice(&s);
        self.integrator.set_memory(memory);
        self.n_steps = n_steps as usize;
        self.noise = noise;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn bulk_modulus_factor_is_one_above_p_cav_and_falls_smoothly_to_a_floor() {
        let pc = 1e5;
        assert_eq!(bulk_modulus_factor(pc, pc), 1.0);
        assert_eq!(bulk_modulus_factor(2e7, pc), 1.0);
        assert_eq!(bulk_modulus_factor(0.0, pc), 1e-6);
        assert_eq!(bulk_modulus_factor(-5e3, pc), 1e-6);
        // Monotone, and C¹ at p_cav: the slope vanishes there.
        let mut last = 0.0;
        for k in 0..=1000 {
            let c = bulk_modulus_factor(pc * k as f64 / 1000.0, pc);
            assert!(c >= last);
            last = c;
        }
        let slope =
            (bulk_modulus_factor(pc, pc) - bulk_modulus_factor(pc * (1.0 - 1e-6), pc)) / 1e-6;
        assert!(slope.abs() < 1e-5, "{slope}");
    }

    use super::*;
    use crate::test_support::default_values;
    use crate::vr;

    fn parameters(set: &[(u32, f64)]) -> NonlinearParameters {
        let mut v = default_values();
        for &(r, x) in set {
            v.set(r, x);
        }
        NonlinearParameters::from_values(&v).unwrap()
    }

    #[test]
    fn rest_is_an_equilibrium() {
        let p = parameters(&[]);
        let d = Dynamics::new(&p);
        let s = d.rest(p.base.xp0, 0.0);
        let mut ds = [0.0; N];
        d.rhs(&s, 0.0, 0.0, &mut ds);
        let scale = [1.0, 1.0, 1.0, 1.0, 1e7, 1e7, 1.0, 1.0];
        for i in 0..N {
            assert!(ds[i].abs() < 1e-9 * scale[i], "{i}: {ds:?}");
        }
        // The default load is the leakage equilibrium: p1 = p2 = (ps + pt)/2.
        assert!((s[ix::P1] - 12.5e6).abs() < 1e-3 && (s[ix::P2] - 12.5e6).abs() < 1e-3);
    }

    #[test]
    fn full_opening_into_the_end_stop_stays_bounded() {
        let p = parameters(&[(vr::xp0, 0.7)]);
        let mut plant = NonlinearPlant::new(&p, 0.0, None);
        let mut t = 0.0;
        for _ in 0..3000 {
            plant.step(1.0, 0.0, t, 1e-3).unwrap();
            t += 1e-3;
            assert!(plant.s[ix::XP] < 0.8 + 2e-3, "{:?}", plant.s);
            assert!(plant.s[ix::P1].abs() < 1e8 && plant.s[ix::P2].abs() < 1e8);
        }
        assert!((plant.s[ix::XP] - 0.8).abs() < 2e-3);
    }

    #[test]
    fn save_and_load_are_bit_identical() {
        let p = parameters(&[(vr::sigma_xp, 1e-4)]);
        let mut a = NonlinearPlant::new(&p, 0.0, None);
        a.step(0.5, 0.0, 0.0, 1e-3).unwrap();
        let mut b = NonlinearPlant::new(&p, 0.0, None);
        let saved = |p: &NonlinearPlant| fmu_core::snapshot::to_bytes(|w| p.save(w));
        fmu_core::snapshot::from_bytes(&saved(&a), |r| b.load(r)).unwrap();
        for i in 0..10 {
            let t = 1e-3 * (i + 1) as f64;
            a.step(0.5, 0.0, t, 1e-3).unwrap();
            b.step(0.5, 0.0, t, 1e-3).unwrap();
        }
        assert_eq!(saved(&a), saved(&b));
    }
}
