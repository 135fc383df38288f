//! The identifiers' model of the valve spool (10), driven by the command
//! as the plant receives it (see `identification`).

use crane_model::Zoh;
use fmu_core::{StateReader, StateWriter};
use nalgebra::{Matrix3, SVector, U3};

use crate::actuator::effective_opening;

/// A model of the valve spool (10), ẍV + 2ζvωv ẋV + ωv² xV = ωv² u, driven
/// by the command with one communication step of delay and stepped exactly
/// (zero-order hold) at the communication step h. Its position is the
/// identifiers' input when enabled (`wv_id > 0`).
#[derive(Clone, Debug, PartialEq)]
pub struct ValveModel {
    /// (xV, ẋV) of the model.
    x: SVector<f64, 2>,
    /// The command the plant receives during the next step.
    pending: f64,
    /// (10) as [[A, B], [0, 0]] on (xV, ẋV, u).
    zoh: Zoh<U3>,
}

impl ValveModel {
    /// `None` for `wv = 0` (the identifiers then see the command itself).
    pub fn new(wv: f64, zv: f64) -> Option<ValveModel> {
        let (w, z) = (wv, zv);
        #[rustfmt::skip]
        let ab = Matrix3::new(
            0.0,    1.0,             0.0,
            -w * w, -2.0 * z * w,    w * w,
            0.0,    0.0,             0.0,
        );
        let mut zoh = Zoh::new(ab);
        // Discretized for the default step now (at ExitInitializationMode),
        // not in the first step.
        zoh.at(crate::DEFAULT_STEP_SIZE);
        (wv > 0.0).then_some(ValveModel {
            x: SVector::zeros(),
            pending: 0.0,
            zoh,
        })
    }

    /// The spool position of the model now.
    pub fn position(&self) -> f64 {
        self.x[0]
    }

    /// The metering opening of the model's spool with an overlap (dead
    /// band) `overlap` on each side: sign(xV) max(|xV| − overlap, 0). With
    /// the dead-band compensation u_db = overlap, a command |u| ≥ the
    /// compensation's ramp width opens the valve by u at rest, but a sign
    /// change makes the spool travel through the dead band first.
    pub fn opening(&self, overlap: f64) -> f64 {
        effective_opening(self.x[0], overlap)
    }

    /// Advance the model over one communication step h, in which the plant
    /// receives the command computed one step before; `u` is the command
    /// computed in this step (the plant's input during the next one).
    pub fn advance(&mut self, u: f64, h: f64) {
        let e = self.zoh.at(h);
        self.x = e.fixed_view::<2, 2>(0, 0) * self.x + e.fixed_view::<2, 1>(0, 2) * self.pending;
        self.pending = u;
    }

    pub(crate) fn save(&self, w: &mut StateWriter) {
        w.reals("x", self.x.as_slice());
        w.real("pending", self.pending);
    }

    pub(crate) fn load(&mut self, r: &mut StateReader) -> Result<(), String> {
        let [x0, x1] = r.reals("x")?;
        self.pending = r.real("pending")?;
        self.x = SVector::<f64, 2>::new(x0, x1);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The valve model's step response against the analytic one of (10)
    /// with ζ < 1, one communication step late (the computation delay).
    #[test]
    fn valve_model_step_response_is_analytic() {
        let (w, z, h) = (100.0_f64, 0.7_f64, 1e-3);
        let mut v = ValveModel::new(w, z).unwrap();
        assert!(ValveModel::new(0.0, z).is_none());
        let wd = w * (1.0 - z * z).sqrt();
        let mut worst: f64 = 0.0;
        for k in 0..200 {
            // The command 1 from step 0 on reaches the valve from step 1 on.
            let tau = (k as f64 - 1.0) * h;
            let want = if tau <= 0.0 {
                0.0
            } else {
                1.0 - (-z * w * tau).exp() * ((wd * tau).cos() + z * w / wd * (wd * tau).sin())
            };
            worst = worst.max((v.position() - want).abs());
            v.advance(1.0, h);
        }
        assert!(worst < 1e-12, "{worst}");
    }
}
