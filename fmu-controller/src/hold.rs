//! The stop action after an impact (§7): an active hold that damps the
//! load's motion with the valve and then keeps the piston where that left
//! it (docs/model.md §9). A closed valve cannot damp it: with the chambers
//! sealed, the load rings on the arm's spring, the oil and the obstacle,
//! and the ringing force moves the piston through the oil's compliance.
//!
//! The piston follows a reference ξ that yields to the load like a damper
//! to the ground ("skyhook"): ξ moves against the load's acceleration,
//! starting at the piston position at detection,
//!
//! ```text
//! ξ' = −β aL,   β = 2 σ_h / ω0²,
//! u  = ξ'/Kx + K1 (ξ − xP),   K1 = ω_h/Kx  (63),
//! ```
//!
//! so ξ − ξ(0) = −β (vL − vL(0)). Through the stiffness M2 ω0² between the
//! cylinder and the load ((23): the model's resonance) that is a force
//! −2 σ_h M2 vL on the load: its motion decays at the rate σ_h whatever the
//! obstacle's stiffness, and ξ comes to rest when the load does. ω_h is the
//! bandwidth of the position loop around ξ.
//!
//! On a stiff obstacle the piston cannot follow ξ's stroke, and the loop
//! would press the load onto it up to the supply pressure. A force limit
//! takes ξ back while the contact-force estimate f̂_c is beyond
//! F_lim = 3 |f_static|:
//!
//! ```text
//! ξ' = −β aL + ω_r (f̂_c − clamp(f̂_c, −F_lim, F_lim)) / (M2 ω0²)
//! ```
//!
//! at a bandwidth of at most ω_r (on a rigid obstacle, where the stiffness
//! from ξ to the contact is M2 ω0²).
//!
//! A load that has rested on the obstacle with its static weight and then
//! leaves it again (f̂_c < 0.2 |f_static|) bounces: the contact is stiff
//! and elastic, and pressing it back with up to F_lim keeps it bouncing at
//! the contact's restitution (the path from the valve to the load, the
//! resonance ω0, is slower than the bounce). From then on the limit is
//! 0.6 |f_static|, and the hold lets the load settle lightly on, or just
//! above, the obstacle. It holds until `impact_reset`, with or without
//! the plant's load-holding valves.
//!
//! The damper's stroke β |vL(0)| leaves a load that has come to rest
//! pressed on the obstacle with up to F_lim. A second stage, from
//! REST_AFTER after detection, eases it back: ξ rises at
//! min(v_s, ω_s (f̂_c − F_rest)/(M2 ω0²)) while f̂_c > F_rest =
//! 1.25 |f_static|, v_s well below the hold's 1 mm/s, and the position
//! loop's bandwidth drops to ω_h,rest (ξ moved so that its command does
//! not jump), which passes half the xP noise on to the valve.
//!
//! Under sensor noise the hold reads estimates instead of the samples
//! (docs/model.md §9, "The hold under noise"): the piston position
//! predicted from the command (23), x̂P' = Kx u, corrected towards xP by a
//! steady-state Kalman gain, and aL through a critically damped low-pass
//! at ω_a, at a lower gain within three standard deviations of its noise.
//! Without them the position loop passes the xP noise at ω_h and the
//! damper the aL noise at β, both white, straight to the valve.

use fmu_core::{StateReader, StateWriter};

use crate::actuator::Command;
use crate::control_model::ControlModel;

/// σ_h (1/s): the decay rate the hold gives the load's motion.
pub const DECAY_HOLD: f64 = 10.0;

/// ω_h (rad/s): the bandwidth of the position loop around ξ.
pub const W_HOLD: f64 = 25.0;

/// The contact force the hold allows, in units of the static load
/// |f_static| the impact detector learnt before the contact.
pub const FORCE_LIMIT: f64 = 3.0;

/// ω_r (rad/s): the force limit's bandwidth on a rigid obstacle.
pub const W_RELIEF: f64 = 30.0;

/// The contact force, in units of |f_static|, below which a load that
/// has carried its static weight on the obstacle has left it: it bounces.
pub const BOUNCE_FLOOR: f64 = 0.2;

/// The force limit after a bounce, in units of |f_static|.
pub const BOUNCE_LIMIT: f64 = 0.6;

/// The second stage: from this long (s) after detection, once the
/// damper's transient (a few 1/σ_h) has decayed, ξ eases the load's
/// contact force towards REST_FORCE |f_static|.
pub const REST_AFTER: f64 = 0.5;

/// The contact force (units of |f_static|) the second stage eases towards:
/// the load resting with its weight, the cylinder carrying nothing more.
pub const REST_FORCE: f64 = 1.25;

/// ω_s (rad/s): the second stage's bandwidth on a rigid obstacle.
pub const W_REST: f64 = 2.0;

/// The second stage's largest rate of ξ (m/s), well below the hold's
/// 1 mm/s bound on the piston speed.
pub const REST_SPEED: f64 = 0.5e-3;

/// ω_h in the second stage (rad/s): the load at rest, the position loop
/// passes less of the xP noise.
pub const W_HOLD_REST: f64 = 12.0;

/// The error rate (m/s) of the piston velocity predicted from the command,
/// Kx u (23), against the true one: the oil's compression and the valve's
/// lag. With the xP noise σ_x it sets the correction's bandwidth
/// ω_x ≈ V_PREDICTION/σ_x (25 rad/s at σ_x = 0.1 mm).
pub const V_PREDICTION: f64 = 2.5e-3;

/// ω_a (rad/s): the corner of the low-pass on aL under noise.
pub const W_ACCELERATION: f64 = 200.0;

/// Within this many standard deviations of its noise, σ_a √(ω_a h/4) (the
/// critically damped low-pass's noise bandwidth), the low-passed aL is
/// mostly noise: the damper takes it at the gain DAMPER_INSIDE only.
pub const DAMPER_DEAD_ZONE: f64 = 3.0;

/// The damper's gain within the dead zone: without any damper the position
/// loop alone leaves the free resonance unstable (tests/test_impact_hold.py).
pub const DAMPER_INSIDE: f64 = 0.6;

/// What the hold reads in a step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sample {
    /// Piston position xP (m).
    pub xp: f64,
    /// Load acceleration aL (m/s²).
    pub al: f64,
    /// The contact-force estimate f̂_c (N).
    pub contact: f64,
    /// The static load f_static (N).
    pub static_load: f64,
    /// The sensor noise on xP and aL.
    pub noise: Noise,
}

/// The sensor noise the hold filters: standard deviations per sample of
/// xP (m) and aL (m/s²); 0 reads the sample itself.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Noise {
    pub xp: f64,
    pub al: f64,
}

impl Noise {
    /// The Kalman gain that corrects the predicted xP each step: the
    /// steady state of a random walk of σ = V_PREDICTION h per step seen
    /// through noise σ_x, g = (√(λ² + 4λ) − λ)/2, λ = (V_PREDICTION h/σ_x)².
    pub fn position_gain(&self, h: f64) -> f64 {
        if self.xp <= 0.0 {
            return 1.0;
        }
        let lambda = (V_PREDICTION * h / self.xp).powi(2);
        ((lambda * lambda + 4.0 * lambda).sqrt() - lambda) / 2.0
    }
}

/// The hold's estimates: x̂P and the low-passed aL with its rate.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Estimate {
    /// x̂P (m).
    pub xp: f64,
    /// The low-passed aL (m/s²) and its rate (m/s³).
    pub al: [f64; 2],
    /// The limited commands of the last two steps, the newest first: the
    /// older is the one applied over the step that ends at this sample.
    pub commands: [f64; 2],
}

impl Estimate {
    fn start(x: &Sample) -> Self {
        Estimate {
            xp: x.xp,
            al: [x.al, 0.0],
            commands: [0.0; 2],
        }
    }

    /// One step to the sample `x`.
    fn update(&mut self, x: &Sample, kx: f64, h: f64) {
        let noise = &x.noise;
        self.xp += h * kx * self.commands[1];
        self.xp += noise.position_gain(h) * (x.xp - self.xp);
        if noise.al > 0.0 {
            let [a, da] = self.al;
            let w = W_ACCELERATION;
            let da = da + h * (w * w * (x.al - a) - 2.0 * w * da);
            self.al = [a + h * da, da];
        } else {
            self.al = [x.al, 0.0];
        }
    }
}

/// The hold's state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Hold {
    /// The reference ξ (m); `None` while not holding.
    pub xi: Option<f64>,
    /// The estimates the hold reads, while holding.
    pub estimate: Estimate,
    /// The contact has carried the static load since detection.
    pub rested: bool,
    /// The load has left the obstacle after resting on it.
    pub bounced: bool,
    /// Time since the hold's first step (s).
    pub age: f64,
}

impl Hold {
    /// The command for the sample `x`: the hold while `impact`, from
    /// ξ = xP at its first step; `impact` false ends it. The estimates
    /// filter the samples' sensor noise. With the model
    /// `m` (identified or given; frozen while latched, as the
    /// identification is held) and the controller's load M2 `m2`. Without
    /// a valid model (Kx, ω0 > 0) the valve is closed.
    pub fn step(
        &mut self,
        impact: bool,
        x: &Sample,
        m: &ControlModel,
        m2: f64,
        u_max: f64,
        h: f64,
    ) -> Command {
        if !impact {
            *self = Hold::default();
            return Command::default();
        }
        if !(m.kx > 0.0 && m.w0 > 0.0) {
            return Command::default();
        }
        let weight = x.static_load.abs();
        self.rested |= x.contact > weight;
        self.bounced |= self.rested && x.contact < BOUNCE_FLOOR * weight;
        let stiffness = m2 * m.w0 * m.w0;
        let limit = weight
            * if self.bounced {
                BOUNCE_LIMIT
            } else {
                FORCE_LIMIT
            };
        let excess = x.contact - x.contact.clamp(-limit, limit);
        match self.xi {
            None => self.estimate = Estimate::start(x),
            Some(_) => {
                self.estimate.update(x, m.kx, h);
                self.age += h;
            }
        }
        // The second stage: a pressing contact eased towards the rest force.
        let rest = if self.age >= REST_AFTER {
            let over = x.contact - REST_FORCE * weight;
            (W_REST * over.max(0.0) / stiffness).min(REST_SPEED)
        } else {
            0.0
        };
        let e = &mut self.estimate;
        let dead = DAMPER_DEAD_ZONE * x.noise.al * (W_ACCELERATION * h / 4.0).sqrt();
        let al = e.al[0] - (1.0 - DAMPER_INSIDE) * e.al[0].clamp(-dead, dead);
        let rate = -2.0 * DECAY_HOLD / (m.w0 * m.w0) * al + W_RELIEF * excess / stiffness + rest;
        let xi = self.xi.get_or_insert(e.xp);
        *xi += rate * h;
        let w_hold = if self.age >= REST_AFTER {
            if self.age - h < REST_AFTER {
                // Bumpless: the loop's command W_HOLD (ξ − x̂P) carries over.
                *xi = e.xp + W_HOLD / W_HOLD_REST * (*xi - e.xp);
            }
            W_HOLD_REST
        } else {
            W_HOLD
        };
        let command = Command::limit((rate + w_hold * (*xi - e.xp)) / m.kx, u_max);
        e.commands = [command.limited, e.commands[0]];
        command
    }

    /// The dynamic state (FMU state): ξ and the contact's history, if holding.
    pub fn save(&self, w: &mut StateWriter) {
        if let Some(x) = self.xi {
            w.real("xi", x);
            w.flag("rested", self.rested);
            w.flag("bounced", self.bounced);
            w.real("age", self.age);
            let e = &self.estimate;
            w.reals(
                "estimate",
                &[e.xp, e.al[0], e.al[1], e.commands[0], e.commands[1]],
            );
        }
    }

    pub fn load(&mut self, r: &mut StateReader) -> Result<(), String> {
        *self = Hold::default();
        if r.has_more() {
            self.xi = Some(r.real("xi")?);
            self.rested = r.flag("rested")?;
            self.bounced = r.flag("bounced")?;
            self.age = r.real("age")?;
            if self.age < 0.0 {
                return Err(format!(
                    "FMU state section laws.hold.age: {} s is before the hold's start",
                    self.age
                ));
            }
            let [xp, a, da, c0, c1] = r.reals("estimate")?;
            if c0.abs() > 1.0 || c1.abs() > 1.0 {
                return Err(format!(
                    "FMU state section laws.hold.estimate: the commands {c0}, {c1} are beyond the valve's range 1"
                ));
            }
            self.estimate = Estimate {
                xp,
                al: [a, da],
                commands: [c0, c1],
            };
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MODEL: ControlModel = ControlModel::NOMINAL;
    const H: f64 = 1e-3;
    const M2: f64 = 6e4;

    fn at(xp: f64, al: f64) -> Sample {
        Sample {
            xp,
            al,
            contact: 0.0,
            static_load: 5e4,
            noise: Noise::default(),
        }
    }

    fn noisy(x: Sample, noise: Noise) -> Sample {
        Sample { noise, ..x }
    }

    /// Without acceleration the hold is the P loop K1 (ξ − xP), K1 =
    /// ω_h/Kx (63), around the piston position at its first step.
    #[test]
    fn at_rest_the_hold_is_a_p_loop_around_the_detection_point() {
        let mut hold = Hold::default();
        assert_eq!(
            hold.step(false, &at(0.4, 0.0), &MODEL, M2, 1.0, H),
            Command::default()
        );
        let first = hold.step(true, &at(0.35, 0.0), &MODEL, M2, 1.0, H);
        assert_eq!(hold.xi, Some(0.35));
        assert_eq!(first.limited, 0.0);
        let u = hold.step(true, &at(0.349, 0.0), &MODEL, M2, 1.0, H).limited;
        let expect = W_HOLD / MODEL.kx * 1e-3;
        assert!((u - expect).abs() < 1e-9 * expect, "{u} {expect}");
        hold.step(false, &at(0.349, 0.0), &MODEL, M2, 1.0, H);
        assert_eq!(hold.xi, None);
    }

    /// A constant load acceleration a moves ξ at −β a per second, and the
    /// command with the piston on last step's ξ is that rate over Kx plus
    /// the position loop's answer to one step of it: the damper.
    #[test]
    fn the_reference_yields_against_the_load_acceleration() {
        let mut hold = Hold::default();
        let a = 0.5;
        let beta = 2.0 * DECAY_HOLD / (MODEL.w0 * MODEL.w0);
        let mut xp = 0.35;
        let mut u = 0.0;
        for _ in 0..100 {
            u = hold.step(true, &at(xp, a), &MODEL, M2, 10.0, H).limited;
            xp = hold.xi.unwrap();
        }
        assert!((hold.xi.unwrap() - (0.35 - beta * a * 100.0 * H)).abs() < 1e-12);
        let expect = -beta * a * (1.0 + W_HOLD * H) / MODEL.kx;
        assert!((u - expect).abs() < 1e-12, "{u} {expect}");
    }

    /// A contact force beyond F_lim moves ξ back at ω_r times the excess
    /// over the rigid path's stiffness M2 ω0² (and forward as much for a
    /// pull beyond it); within F_lim it does not.
    #[test]
    fn beyond_the_force_limit_the_reference_gives_back() {
        let mut hold = Hold::default();
        let inside = Sample {
            contact: 9e4,
            ..at(0.3, 0.0)
        };
        hold.step(true, &inside, &MODEL, M2, 1.0, H);
        hold.step(true, &inside, &MODEL, M2, 1.0, H);
        assert_eq!(hold.xi, Some(0.3));
        let beyond = Sample {
            contact: 1.7e5,
            ..inside
        };
        hold.step(true, &beyond, &MODEL, M2, 1.0, H);
        let expect = 0.3 + W_RELIEF * 2e4 / (M2 * MODEL.w0 * MODEL.w0) * H;
        assert!((hold.xi.unwrap() - expect).abs() < 1e-15);
        let below = Sample {
            contact: -1.7e5,
            ..inside
        };
        let mut pulled = Hold::default();
        pulled.step(true, &below, &MODEL, M2, 1.0, H);
        assert!((pulled.xi.unwrap() - (0.6 - expect)).abs() < 1e-15);
    }

    /// A contact of 0.7 |f_static| is within F_lim, until the load has
    /// rested on the obstacle (f̂_c > |f_static|) and left it (f̂_c <
    /// 0.2 |f_static|): then it is beyond the bounce's limit 0.6 |f_static|.
    #[test]
    fn after_a_bounce_the_force_limit_is_lower() {
        let mut hold = Hold::default();
        let with = |contact| Sample {
            contact,
            ..at(0.3, 0.0)
        };
        hold.step(true, &with(0.7 * 5e4), &MODEL, M2, 1.0, H);
        hold.step(true, &with(0.7 * 5e4), &MODEL, M2, 1.0, H);
        assert_eq!(hold.xi, Some(0.3));
        hold.step(true, &with(0.1 * 5e4), &MODEL, M2, 1.0, H);
        assert!(!hold.bounced, "it has not rested on the obstacle yet");
        hold.step(true, &with(1.1 * 5e4), &MODEL, M2, 1.0, H);
        hold.step(true, &with(0.1 * 5e4), &MODEL, M2, 1.0, H);
        assert!(hold.bounced);
        assert_eq!(hold.xi, Some(0.3));
        hold.step(true, &with(0.7 * 5e4), &MODEL, M2, 1.0, H);
        let expect = 0.3 + W_RELIEF * 0.1 * 5e4 / (M2 * MODEL.w0 * MODEL.w0) * H;
        assert!((hold.xi.unwrap() - expect).abs() < 1e-15);
        hold.step(false, &with(0.0), &MODEL, M2, 1.0, H);
        hold.step(true, &with(0.7 * 5e4), &MODEL, M2, 1.0, H);
        assert!(!hold.bounced, "a new hold starts without the history");
    }

    /// From REST_AFTER on, a contact beyond REST_FORCE |f_static| moves ξ
    /// up at W_REST times the excess over M2 ω0², at most REST_SPEED; at or
    /// below it, and before REST_AFTER, not at all.
    #[test]
    fn the_second_stage_eases_a_pressing_contact() {
        let stiffness = M2 * MODEL.w0 * MODEL.w0;
        let over = 2e3; // N beyond REST_FORCE |f_static|: within REST_SPEED
        assert!(W_REST * over / stiffness < REST_SPEED);
        for (contact, speed) in [
            (REST_FORCE * 5e4, 0.0),
            (REST_FORCE * 5e4 + over, W_REST * over / stiffness),
            (2.0 * 5e4, REST_SPEED),
        ] {
            let mut hold = Hold::default();
            let x = Sample {
                contact,
                ..at(0.3, 0.0)
            };
            let steps = (REST_AFTER / H).round() as usize;
            for _ in 0..steps {
                hold.step(true, &x, &MODEL, M2, 1.0, H);
            }
            assert_eq!(hold.xi, Some(0.3), "nothing before REST_AFTER");
            hold.step(true, &x, &MODEL, M2, 1.0, H);
            let xi = hold.xi.unwrap();
            hold.step(true, &x, &MODEL, M2, 1.0, H);
            let moved = hold.xi.unwrap() - xi;
            assert!((moved - speed * H).abs() < 1e-15, "{contact}: {moved}");
        }
    }

    /// At REST_AFTER the position loop's gain drops to W_HOLD_REST, and ξ
    /// is moved so that the loop's command does not jump.
    #[test]
    fn the_second_stage_starts_bumpless() {
        let mut hold = Hold::default();
        hold.step(true, &at(0.3, 0.0), &MODEL, M2, 1.0, H);
        let steps = (REST_AFTER / H).round() as usize;
        let mut before = 0.0;
        for k in 1..=steps + 1 {
            let u = hold.step(true, &at(0.299, 0.0), &MODEL, M2, 1.0, H).limited;
            if k == steps - 1 {
                before = u;
            }
            if k == steps + 1 {
                assert!((u - before).abs() < 1e-12 * before, "{u} {before}");
            }
        }
        let expect = 0.299 + W_HOLD / W_HOLD_REST * 1e-3;
        assert!((hold.xi.unwrap() - expect).abs() < 1e-12);
    }

    /// The closed-form gain is the fixed point of the scalar Riccati
    /// recursion P⁻ = P + q, g = P⁻/(P⁻ + r), P = (1 − g) P⁻.
    #[test]
    fn the_position_gain_is_the_steady_kalman_gain() {
        let noise = Noise { xp: 1e-4, al: 0.05 };
        let (q, r) = ((V_PREDICTION * H).powi(2), 1e-8);
        let (mut p, mut g) = (0.0, 0.0);
        for _ in 0..100_000 {
            let prior = p + q;
            g = prior / (prior + r);
            p = (1.0 - g) * prior;
        }
        assert!((noise.position_gain(H) - g).abs() < 1e-12 * g, "{g}");
        assert_eq!(Noise::default().position_gain(H), 1.0);
    }

    /// Under noise x̂P moves by h Kx u of the command two steps back (the
    /// one applied over the step that ends at the sample), and a sample off
    /// x̂P pulls it by the gain only.
    #[test]
    fn the_piston_position_is_predicted_from_the_command() {
        let noise = Noise { xp: 1e-4, al: 0.0 };
        let mut hold = Hold::default();
        hold.step(true, &noisy(at(0.3, 0.0), noise), &MODEL, M2, 1.0, H);
        hold.estimate.commands = [0.0, 0.5];
        hold.step(true, &noisy(at(0.3, 0.0), noise), &MODEL, M2, 1.0, H);
        let predicted = 0.3 + H * MODEL.kx * 0.5;
        let g = noise.position_gain(H);
        let expect = predicted + g * (0.3 - predicted);
        assert!((hold.estimate.xp - expect).abs() < 1e-15);
        assert!(g > 0.01 && g < 0.1, "{g}");
    }

    /// Under aL noise, an acceleration within the dead zone moves ξ at
    /// DAMPER_INSIDE of the damper's rate; without noise, at the full rate.
    #[test]
    fn within_the_dead_zone_the_damper_is_weaker() {
        let dead = DAMPER_DEAD_ZONE * 0.05 * (W_ACCELERATION * H / 4.0).sqrt();
        let a = 0.5 * dead;
        let beta = 2.0 * DECAY_HOLD / (MODEL.w0 * MODEL.w0);
        for (noise, gain) in [
            (Noise { xp: 0.0, al: 0.05 }, DAMPER_INSIDE),
            (Noise::default(), 1.0),
        ] {
            let mut hold = Hold::default();
            hold.step(true, &noisy(at(0.3, a), noise), &MODEL, M2, 1.0, H);
            hold.estimate.al = [a, 0.0];
            let xi = hold.xi.unwrap();
            hold.step(true, &noisy(at(0.3, a), noise), &MODEL, M2, 1.0, H);
            let moved = hold.xi.unwrap() - xi;
            assert!(
                (moved + gain * beta * a * H).abs() < 1e-9 * beta * a * H,
                "{moved}"
            );
        }
    }

    #[test]
    fn without_a_model_the_valve_is_closed() {
        let mut hold = Hold::default();
        let none = ControlModel { kx: 0.0, ..MODEL };
        assert_eq!(
            hold.step(true, &at(0.3, 1.0), &none, M2, 1.0, H),
            Command::default()
        );
    }

    #[test]
    fn save_load_round_trip() {
        let mut hold = Hold::default();
        for k in 0..10 {
            let x = Sample {
                contact: 6e4,
                ..at(0.4, 0.1)
            };
            hold.step(k > 5, &x, &MODEL, M2, 1.0, H);
        }
        assert!(hold.rested);
        let mut other = Hold::default();
        let bytes = fmu_core::snapshot::to_bytes(|w| hold.save(w));
        fmu_core::snapshot::from_bytes(&bytes, |r| other.load(r)).unwrap();
        assert_eq!(hold, other);
        assert!(other.age > 0.0);
        let mut young = hold;
        young.age = -1.0;
        let bytes = fmu_core::snapshot::to_bytes(|w| young.save(w));
        assert!(fmu_core::snapshot::from_bytes(&bytes, |r| other.load(r)).is_err());
        let short = fmu_core::snapshot::to_bytes(|w| w.reals("xi", &[0.0; 3]));
        assert!(fmu_core::snapshot::from_bytes(&short, |r| other.load(r)).is_err());
    }
}
