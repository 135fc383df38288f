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
}

/// The hold's state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Hold {
    /// The reference ξ (m); `None` while not holding.
    pub xi: Option<f64>,
    /// The contact has carried the static load since detection.
    pub rested: bool,
    /// The load has left the obstacle after resting on it.
    pub bounced: bool,
}

impl Hold {
    /// The command for the sample `x`: the hold while `impact`, from
    /// ξ = xP at its first step; `impact` false ends it. With the model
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
        let rate = -2.0 * DECAY_HOLD / (m.w0 * m.w0) * x.al + W_RELIEF * excess / stiffness;
        let xi = self.xi.get_or_insert(x.xp);
        *xi += rate * h;
        Command::limit((rate + W_HOLD * (*xi - x.xp)) / m.kx, u_max)
    }

    /// The dynamic state (FMU state): ξ and the contact's history, if holding.
    pub fn save(&self, w: &mut StateWriter) {
        if let Some(x) = self.xi {
            w.real("xi", x);
            w.flag("rested", self.rested);
            w.flag("bounced", self.bounced);
        }
    }

    pub fn load(&mut self, r: &mut StateReader) -> Result<(), String> {
        *self = Hold::default();
        if r.has_more() {
            self.xi = Some(r.real("xi")?);
            self.rested = r.flag("rested")?;
            self.bounced = r.flag("bounced")?;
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
        }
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
        let short = fmu_core::snapshot::to_bytes(|w| w.reals("xi", &[0.0; 3]));
        assert!(fmu_core::snapshot::from_bytes(&short, |r| other.load(r)).is_err());
    }
}
