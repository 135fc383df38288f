//! One-sided spring-damper contacts of the nonlinear plant (docs/model.md §3.3):
//! the cylinder's end stops at xP = 0 and xP = l, and the obstacle under the
//! load. The damping force is limited by the spring force, as in Modelica's
//! `Translational.Components.ElastoGap`, so the contact force is continuous,
//! zero at first touch and never pulls.

/// A stiff spring-damper that acts only while penetrated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Stiffness (N/m).
    pub k: f64,
    /// Damping (N·s/m).
    pub d: f64,
}

impl Contact {
    /// The force (>= 0) for penetration `pen` (m) growing at `pen_rate` (m/s).
    pub fn force(&self, pen: f64, pen_rate: f64) -> f64 {
        if pen <= 0.0 {
            return 0.0;
        }
        let spring = self.k * pen;
        spring + (self.d * pen_rate).clamp(-spring, spring)
    }
}

/// The end stops of the piston: the force on the piston (N, +x positive) at
/// position `xp` and velocity `vp`, for a stroke [0, l].
pub fn end_stop_force(stop: &Contact, l: f64, xp: f64, vp: f64) -> f64 {
    if xp < 0.0 {
        stop.force(-xp, -vp)
    } else if xp > l {
        -stop.force(xp - l, vp)
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contact_is_one_sided_continuous_and_never_pulls() {
        let c = Contact { k: 1e6, d: 1e5 };
        assert_eq!(c.force(-1e-3, 1.0), 0.0);
        assert_eq!(c.force(0.0, 1.0), 0.0);
        assert!((c.force(1e-3, 0.0) - 1e3).abs() < 1e-9);
        // Leaving fast: damping limited, the force stays >= 0.
        assert_eq!(c.force(1e-3, -10.0), 0.0);
        // Entering fast: at most twice the spring force.
        assert!((c.force(1e-3, 10.0) - 2e3).abs() < 1e-9);
    }

    #[test]
    fn end_stops_push_back_into_the_stroke() {
        let c = Contact { k: 1e9, d: 1e6 };
        assert!(end_stop_force(&c, 0.8, -1e-4, -0.1) > 0.0);
        assert!(end_stop_force(&c, 0.8, 0.8 + 1e-4, 0.1) < 0.0);
        assert_eq!(end_stop_force(&c, 0.8, 0.4, 1.0), 0.0);
    }
}
