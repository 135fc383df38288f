//! The four-edge servo valve of the nonlinear plant (docs/model.md §3.2): the
//! orifice law (7) on each metering edge P→A, B→T, P→B, A→T, regularized
//! near Δp = 0, spool saturation and overlap (dead band), laminar spool
//! leakage, and pump flow saturation. Its linearization at rest is (8)(9).

/// Valve constants derived from the parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct Valve {
    /// Supply and tank pressure (Pa).
    pub ps: f64,
    pub pt: f64,
    /// Orifice coefficient Cv = Cq d sqrt(2/ρ) per unit opening (7), in
    /// m³/(s·√Pa): Cv = Kq / sqrt_reg((ps − pt)/2, Δp_reg).
    pub cv: f64,
    /// Laminar leakage conductance of each land, Kl = Kc/2 (m³/(s·Pa)).
    pub kl: f64,
    /// Overlap (dead band) as a fraction of the spool's range.
    pub overlap: f64,
    /// Regularization pressure of the orifice law (Pa).
    pub dp_reg: f64,
    /// Largest pump flow (m³/s).
    pub q_pump: f64,
    /// Load-holding valves (docs/model.md §3.2): `Some(a_pilot)`, the spool
    /// opening beyond the overlap at which the pilot has fully opened a
    /// chamber's check valve for outflow; `None` = no load-holding valves.
    pub holding: Option<f64>,
}

/// Flows of the valve at one instant (m³/s).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Flows {
    /// Into chamber 1 (q1 of (4)).
    pub q1: f64,
    /// Out of chamber 2 (q2 of (5)).
    pub q2: f64,
}

/// sign(Δp) sqrt(|Δp|), made smooth and finite near 0:
/// Δp / (Δp² + Δp_reg²)^(1/4). Odd, slope 1/sqrt(Δp_reg) at 0, and within a
/// relative (Δp_reg/Δp)²/4 of the orifice law for |Δp| ≫ Δp_reg.
pub fn sqrt_reg(dp: f64, dp_reg: f64) -> f64 {
    dp / (dp * dp + dp_reg * dp_reg).sqrt().sqrt()
}

impl Valve {
    pub fn new(ps: f64, pt: f64, kq: f64, kc: f64, overlap: f64, dp_reg: f64, q_pump: f64) -> Self {
        Valve {
            ps,
            pt,
            cv: kq / sqrt_reg(0.5 * (ps - pt), dp_reg),
            kl: 0.5 * kc,
            overlap,
            dp_reg,
            q_pump,
            holding: None,
        }
    }

    /// With a pilot-operated check valve between each service port and its
    /// chamber (`a_pilot` > 0: the opening that fully pilots it open).
    pub fn with_load_holding(self, a_pilot: Option<f64>) -> Self {
        Valve {
            holding: a_pilot,
            ..self
        }
    }

    /// The spool position the flow sees: saturated, |xV| <= 1.
    pub fn saturated(xv: f64) -> f64 {
        xv.clamp(-1.0, 1.0)
    }

    /// Openings beyond the overlap: (P→A and B→T, P→B and A→T), each >= 0.
    /// Outside the dead band the gain is that of the critically lapped valve.
    pub fn openings(&self, xv: f64) -> (f64, f64) {
        let x = Self::saturated(xv);
        ((x - self.overlap).max(0.0), (-x - self.overlap).max(0.0))
    }

    /// q1 (into chamber 1) and q2 (out of chamber 2) at spool position `xv`
    /// and chamber pressures p1, p2 (absolute).
    pub fn flows(&self, xv: f64, p1: f64, p2: f64) -> Flows {
        let (a_pos, a_neg) = self.openings(xv);
        let (mut q_pa, mut q_bt, mut q_pb, mut q_at) = (0.0, 0.0, 0.0, 0.0);
        if a_pos > 0.0 {
            q_pa = self.cv * a_pos * sqrt_reg(self.ps - p1, self.dp_reg); // (7), P→A
            q_bt = self.cv * a_pos * sqrt_reg(p2 - self.pt, self.dp_reg); // (7), B→T
        }
        if a_neg > 0.0 {
            q_pb = self.cv * a_neg * sqrt_reg(self.ps - p2, self.dp_reg); // (7), P→B
            q_at = self.cv * a_neg * sqrt_reg(p1 - self.pt, self.dp_reg); // (7), A→T
        }
        // Pump saturation: supply flow demanded beyond q_pump is not delivered;
        // the supply edges share what the pump gives.
        let demand = q_pa.max(0.0) + q_pb.max(0.0);
        if demand > self.q_pump {
            let s = self.q_pump / demand;
            q_pa *= s;
            q_pb *= s;
        }
        // Laminar leakage across the lands: P→A minus A→T, and B→T minus P→B.
        let leak1 = self.kl * ((self.ps - p1) - (p1 - self.pt));
        let leak2 = self.kl * ((p2 - self.pt) - (self.ps - p2));
        let (mut q1, mut q2) = (q_pa - q_at + leak1, q_bt - q_pb + leak2);
        if let Some(a_pilot) = self.holding {
            // Each chamber's check valve passes flow into the chamber freely
            // and flow out of it only as far as its pilot opens it: chamber 1
            // drains when the spool opens A→T (a−), chamber 2 when it opens
            // B→T (a+). Closed spool: what would leak out stays in.
            if q1 < 0.0 {
                q1 *= pilot_opening(a_neg, a_pilot);
            }
            if q2 > 0.0 {
                q2 *= pilot_opening(a_pos, a_pilot);
            }
        }
        Flows { q1, q2 }
    }
}

/// The fraction a pilot-operated check valve is open for outflow at spool
/// opening `a` beyond the overlap: 3σ² − 2σ³ of σ = clamp(a/a_pilot, 0, 1)
/// (0 closed, 1 fully open from a_pilot on, C¹ at both ends).
pub fn pilot_opening(a: f64, a_pilot: f64) -> f64 {
    let x = (a / a_pilot).clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn valve(overlap: f64) -> Valve {
        Valve::new(25e6, 0.0, 1.667e-3, 2e-11, overlap, 1e5, 1.0)
    }

    #[test]
    fn regularized_root_is_odd_finite_and_close_to_the_orifice_law() {
        assert_eq!(sqrt_reg(0.0, 1e5), 0.0);
        assert_eq!(sqrt_reg(-4e6, 1e5), -sqrt_reg(4e6, 1e5));
        let rel = sqrt_reg(12.5e6, 1e5) / 12.5e6f64.sqrt() - 1.0;
        assert!(rel.abs() < 1e-4, "{rel}");
        // Slope at zero is 1/sqrt(Δp_reg): finite, no division by zero.
        let slope = sqrt_reg(1.0, 1e5) / 1.0;
        assert!((slope * 1e5f64.sqrt() - 1.0).abs() < 1e-9);
        assert!(sqrt_reg(1e-300, 1e5).is_finite());
    }

    #[test]
    fn linearization_at_rest_is_kq_and_kc() {
        // (8)(9) at p1 = p2 = (ps + pt)/2, xV = 0: ∂q1/∂xV = Kq, ∂q1/∂p1 = −Kc,
        // ∂q2/∂xV = Kq, ∂q2/∂p2 = +Kc.
        let v = valve(0.0);
        let p0 = 12.5e6;
        let (dx, dp) = (1e-7, 1.0);
        for sign in [1.0, -1.0] {
            let q = v.flows(sign * dx, p0, p0);
            assert!((q.q1 / (sign * dx) / 1.667e-3 - 1.0).abs() < 1e-6, "{q:?}");
            assert!((q.q2 / (sign * dx) / 1.667e-3 - 1.0).abs() < 1e-6, "{q:?}");
        }
        let kc1 = -(v.flows(0.0, p0 + dp, p0).q1 - v.flows(0.0, p0 - dp, p0).q1) / (2.0 * dp);
        let kc2 = (v.flows(0.0, p0, p0 + dp).q2 - v.flows(0.0, p0, p0 - dp).q2) / (2.0 * dp);
        assert!((kc1 / 2e-11 - 1.0).abs() < 1e-6, "{kc1}");
        assert!((kc2 / 2e-11 - 1.0).abs() < 1e-6, "{kc2}");
    }

    #[test]
    fn overlap_gives_a_dead_band_and_saturation_limits_the_opening() {
        let v = valve(0.05);
        let q = v.flows(0.04, 12.5e6, 12.5e6);
        assert_eq!((q.q1, q.q2), (0.0, 0.0));
        assert_eq!(v.openings(0.3), (0.25, 0.0));
        assert_eq!(v.openings(-2.0), (0.0, 0.95));
        assert_eq!(v.flows(1.5, 5e6, 5e6), v.flows(1.0, 5e6, 5e6));
    }

    #[test]
    fn load_holding_valves_seal_outflow_until_piloted_open() {
        let open = valve(0.05);
        let held = valve(0.05).with_load_holding(Some(0.01));
        // Closed spool, load pressure high in chamber 1 and low in 2: both
        // leakages would flow out of the chambers; the check valves seal them.
        let (p1, p2) = (16e6, 8e6);
        let q = open.flows(0.0, p1, p2);
        assert!(q.q1 < 0.0 && q.q2 < 0.0, "{q:?}");
        let h = held.flows(0.0, p1, p2);
        assert_eq!(h.q1, 0.0);
        assert_eq!(h.q2, q.q2); // into chamber 2: passes
        let q = open.flows(0.0, 8e6, 16e6);
        let h = held.flows(0.0, 8e6, 16e6);
        assert_eq!((h.q1, h.q2), (q.q1, 0.0));
        // Opened beyond the pilot opening the valve is the open one.
        for xv in [-0.5, -0.07, 0.5] {
            assert_eq!(held.flows(xv, p1, p2), open.flows(xv, p1, p2), "{xv}");
        }
        // Partly piloted: a fraction of the outflow.
        let x = -(0.05 + 0.005);
        let (q, h) = (open.flows(x, p1, p2), held.flows(x, p1, p2));
        assert!(
            (h.q1 - 0.5 * q.q1).abs() < 1e-12 * q.q1.abs(),
            "{h:?} {q:?}"
        );
        assert_eq!(pilot_opening(0.0, 0.01), 0.0);
        assert_eq!(pilot_opening(0.02, 0.01), 1.0);
    }

    #[test]
    fn pump_saturation_caps_the_supply_flow() {
        let mut v = valve(0.0);
        v.kl = 0.0;
        let free = v.flows(1.0, 5e6, 5e6);
        v.q_pump = 0.5 * free.q1;
        let q = v.flows(1.0, 5e6, 5e6);
        assert!((q.q1 - 0.5 * free.q1).abs() < 1e-15);
        // The return edge is not limited by the pump.
        assert_eq!(q.q2, free.q2);
    }
}
