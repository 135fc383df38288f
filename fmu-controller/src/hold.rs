//! The stop action after an impact (§7): an active hold around the piston
//! position at detection that damps the load's resonance with the valve
//! (docs/model.md §9). A closed valve cannot damp it: with the chambers
//! sealed, the load rings on the arm's spring, the oil and the obstacle,
//! and the ringing force moves the piston through the oil's compliance.
//!
//! The hold is the PID type's structure without the integrator: a P
//! position loop at ω_h (F1 = K1, F2 = 1: ζa = 1/2 makes ωI = ωa (61))
//! plus the pressure feedback F3 (65)–(70), designed on the controller's
//! model for the damping ζ_h:
//!
//! ```text
//! u = K1 (x_hold − xP − F3 pLe),   K1 = ω_h/Kx  (63),
//! K3 = 2 (ζ_h − ζ0)/(ω0 K1 Kp1)   (69)
//! ```
//!
//! so K1 K3 = 2 (ζ_h − ζ0)/(ω0 Kp1) does not depend on ω_h. It holds
//! until `impact_reset`, with or without the plant's load-holding valves.

use fmi2::{StateReader, StateWriter};

use crate::actuator::Command;
use crate::control_model::ControlModel;
use crate::pid_type::{Design, Feedback, Gains, PidType};

/// ω_h (rad/s): slow, so the position loop hardly pulls the piston back
/// while F3 damps; it only takes up a drift.
pub const W_HOLD: f64 = 2.0;

/// ζ_h: the damping F3 is designed to give the free plant's resonance.
pub const Z_HOLD: f64 = 0.4;

/// F3's spread r (corners ω0/r, ω0 r): narrower than the PID type's, so
/// F3 answers the contact force's step only briefly.
pub const SPREAD_HOLD: f64 = 2.0;

const DESIGN: Design = Design {
    wa: W_HOLD,
    za: 0.5,
    z0e: Z_HOLD,
    spread: SPREAD_HOLD,
    feedback: Feedback::Pressure,
};

/// The hold's state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Hold {
    filters: PidType,
    gains: Option<Gains>,
    /// The piston position at detection (m); `None` while not holding.
    pub x_hold: Option<f64>,
}

impl Hold {
    /// Every step, with the model `m` (identified or given; frozen while
    /// latched, as the identification is held): the gains, and F3 on pLe
    /// so that it has settled when a detection comes.
    pub fn track(&mut self, m: &ControlModel, xp: f64, ple: f64, h: f64) {
        if let Some(g) = Gains::new(m, &DESIGN) {
            self.gains = Some(g);
        }
        if let Some(g) = &self.gains {
            self.filters
                .filter(g, self.x_hold.unwrap_or(xp), xp, ple, h);
        }
    }

    /// The command after `track`: the hold while `impact`, from the
    /// piston position `xp` at its first step; `impact` false ends it.
    /// Without gains (no valid model yet) the valve is closed.
    pub fn step(&mut self, impact: bool, xp: f64, u_max: f64) -> Command {
        if !impact {
            self.x_hold = None;
            return Command::default();
        }
        // The first step's w was computed with xr = xP, which is x_hold.
        self.x_hold.get_or_insert(xp);
        match &self.gains {
            Some(g) => Command::limit(g.k1 * self.filters.error, u_max),
            None => Command::default(),
        }
    }

    /// The dynamic state (FMU state): the filters and the held position, if any.
    pub fn save(&self, w: &mut StateWriter) {
        w.part("filters", |w| self.filters.save(w));
        if let Some(x) = self.x_hold {
            w.real("x_hold", x);
        }
    }

    pub fn load(&mut self, r: &mut StateReader) -> Result<(), String> {
        r.part("filters", |r| self.filters.load(r))?;
        self.x_hold = if r.has_more() {
            Some(r.real("x_hold")?)
        } else {
            None
        };
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MODEL: ControlModel = ControlModel::NOMINAL;

    /// With pLe constant F3 passes nothing (a band-pass): the hold is the
    /// P loop K1 (x_hold − xP), K1 = ω_h/Kx (63), around the position at
    /// the detection's first step.
    #[test]
    fn at_constant_pressure_the_hold_is_a_p_loop_around_the_detection_point() {
        let mut hold = Hold::default();
        let (h, ple) = (1e-3, 4e6);
        for _ in 0..2000 {
            hold.track(&MODEL, 0.4, ple, h);
            assert_eq!(hold.step(false, 0.4, 1.0), Command::default());
        }
        hold.track(&MODEL, 0.35, ple, h);
        let first = hold.step(true, 0.35, 1.0);
        assert_eq!(hold.x_hold, Some(0.35));
        assert!(first.limited.abs() < 1e-12, "{first:?}");
        hold.track(&MODEL, 0.349, ple, h);
        let u = hold.step(true, 0.349, 1.0).limited;
        let expect = W_HOLD / MODEL.kx * 1e-3;
        assert!((u - expect).abs() < 1e-9 * expect, "{u} {expect}");
        hold.track(&MODEL, 0.349, ple, h);
        hold.step(false, 0.349, 1.0);
        assert_eq!(hold.x_hold, None);
    }

    /// A rise of pLe at the resonance lifts the piston (u > 0 against the
    /// load): F3 with the K3 of (69) for ζ_h.
    #[test]
    fn a_pressure_rise_is_answered_by_f3_with_the_gain_of_69() {
        let mut hold = Hold::default();
        let h = 1e-4;
        let g = Gains::new(&MODEL, &DESIGN).unwrap();
        let mut err: f64 = 0.0;
        for k in 0..200_000 {
            let t = k as f64 * h;
            let v = 1e5 * (MODEL.w0 * t).sin();
            hold.track(&MODEL, 0.4, v, h);
            let u = hold.step(true, 0.4, 1e9).limited;
            if t > 15.0 {
                // F3 at ω0: gain K3, zero phase; u = −K1 K3 pLe.
                err = err.max((u + g.k1 * g.k3 * v).abs() / (g.k1 * g.k3 * 1e5));
            }
        }
        assert!(err < 2e-3, "{err}");
    }

    #[test]
    fn save_load_round_trip() {
        let mut hold = Hold::default();
        for k in 0..10 {
            hold.track(&MODEL, 0.4, 4e6 + k as f64, 1e-3);
            hold.step(k > 5, 0.4, 1.0);
        }
        let mut other = Hold::default();
        let bytes = fmi2::snapshot::to_bytes(|w| hold.save(w));
        fmi2::snapshot::from_bytes(&bytes, |r| other.load(r)).unwrap();
        other.gains = hold.gains;
        assert_eq!(hold, other);
        let short = fmi2::snapshot::to_bytes(|w| w.reals("filters", &[0.0; 3]));
        assert!(fmi2::snapshot::from_bytes(&short, |r| other.load(r)).is_err());
    }
}
