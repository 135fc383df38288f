//! The variable table of CraneController: the one place each variable is
//! described. The XML, the run-time checks and the header derive from it.

use modeldesc::{Causality, Variable as V, vr};

use crate::vr;

pub const MODES: &[(&str, &str)] = &[
    (
        "proportional",
        "Plain proportional control u = KP (xr - xp)",
    ),
    (
        "fixed",
        "PID type with pressure feedback (62)-(70), model parameters Kx w0 z0 Kp1 given",
    ),
    (
        "adaptive",
        "Identification from t = 0 under P control; the PID type with the identified model from t_adapt",
    ),
];

pub const FEEDBACKS: &[(&str, &str)] = &[
    (
        "pressure",
        "F3 acts on the effective load pressure pLe (65)",
    ),
    (
        "acceleration",
        "F3 acts on the load acceleration aL, Kp1 replaced by Ka = Kx (25)",
    ),
];

pub fn variables() -> Vec<V> {
    let out = Causality::Output;
    vec![
        V::input(vr!(xr), 0.4, "m", "Piston position reference").display("mm"),
        V::input(
            vr!(xp),
            0.4,
            "m",
            "Measured piston position, plant output y1 (16)",
        )
        .display("mm"),
        V::input(
            vr!(pLe),
            0.0,
            "Pa",
            "Measured effective load pressure, plant output y2 (17)",
        )
        .display("MPa"),
        V::input(
            vr!(aL),
            0.0,
            "m/s2",
            "Measured load acceleration, plant output y3 (18)",
        ),
        V::boolean(
            vr!(freeze),
            Causality::Input,
            Some(false),
            "True freezes the identification (a_t = 0), e.g. in known nonlinear regions",
        ),
        V::output(
            vr!(u),
            "1",
            "Valve command: limited to u_max, then dead-band compensated",
        ),
        V::output(
            vr!(u_limited),
            "1",
            "Limited command before dead-band compensation; the identifiers' input",
        ),
        V::integer(
            vr!(active_mode),
            out,
            None,
            "Active controller: 1 proportional, 2 PID type",
        ),
        V::output(
            vr!(Kx_hat),
            "m/s",
            "Estimated velocity gain Kx per unit u (23)",
        ),
        V::output(vr!(w0_hat), "rad/s", "Estimated resonance frequency (24)"),
        V::output(vr!(z0_hat), "1", "Estimated resonance damping (24)"),
        V::output(
            vr!(Kp1_hat),
            "Pa.s",
            "Estimated pressure gain Kp1 per unit u (24)",
        )
        .display("MPa.s"),
        V::output(
            vr!(Kp2_hat),
            "Pa",
            "Estimated pressure gain Kp2 per unit u (24)",
        )
        .display("MPa"),
        V::output(
            vr!(lambda_x),
            "1",
            "Forgetting factor of the position identifier (85)",
        ),
        V::output(
            vr!(lambda_p),
            "1",
            "Forgetting factor of the pressure identifier (85)",
        ),
        V::output(
            vr!(trace_Px),
            "1",
            "Covariance trace of the position identifier (<= Gamma_max)",
        ),
        V::output(
            vr!(trace_Pp),
            "1",
            "Covariance trace of the pressure identifier (<= Gamma_max)",
        ),
        V::output(
            vr!(w_idx),
            "1/s",
            "Identification bandwidth (1 - lambda_x)/T of the position identifier (80)",
        ),
        V::output(
            vr!(w_idp),
            "1/s",
            "Identification bandwidth (1 - lambda_p)/T of the pressure identifier (80)",
        ),
        V::output(vr!(K1), "1/m", "Gain K1 = wa/Kx (63)"),
        V::output(
            vr!(K3),
            "1",
            "Gain K3 (69): m/Pa with pressure feedback, s2 with acceleration feedback",
        ),
        V::boolean(
            vr!(limited),
            out,
            None,
            "True while the command is limited to u_max",
        ),
        V::output(
            vr!(a_x),
            "1",
            "Dead-zone factor a_t of the position identifier (86); 0 when frozen",
        ),
        V::output(
            vr!(a_p),
            "1",
            "Dead-zone factor a_t of the pressure identifier (86); 0 when frozen",
        ),
        V::enumeration(
            vr!(mode),
            "CraneController.Mode",
            MODES,
            3,
            "Controller: proportional, fixed (PID type, given model) or adaptive",
        ),
        V::enumeration(
            vr!(feedback),
            "CraneController.Feedback",
            FEEDBACKS,
            1,
            "Damping feedback of F3: load pressure or load acceleration",
        ),
        V::parameter(
            vr!(t_adapt),
            10.0,
            "s",
            "Adaptive mode: time at which the PID type takes over from P control",
        )
        .non_negative(),
        V::parameter(
            vr!(KP),
            8.0,
            "1/m",
            "Gain of the proportional controller (also before t_adapt)",
        )
        .positive()
        .tunable(),
        V::parameter(
            vr!(wa),
            4.0,
            "rad/s",
            "Closed position loop frequency omega_a (54)(61)",
        )
        .positive()
        .tunable(),
        V::parameter(
            vr!(za),
            0.8,
            "1",
            "Closed position loop damping zeta_a; sets the overshoot (58)",
        )
        .positive()
        .tunable(),
        V::parameter(
            vr!(z0e),
            0.5,
            "1",
            "Resonance damping zeta_0e given by the feedback F3 (69)",
        )
        .positive()
        .tunable(),
        V::parameter(
            vr!(spread),
            8.0,
            "1",
            "F3 band-pass corners omega0/r and omega0*r (65); r > 1",
        )
        .min_bound(1.0, false)
        .tunable(),
        V::parameter(
            vr!(u_max),
            0.9,
            "1",
            "Command limit, below the valve's saturation",
        )
        .range(0.0, 1.0)
        .min_bound(0.0, false)
        .tunable(),
        V::parameter(
            vr!(u_db),
            0.0,
            "1",
            "Dead-band compensation: added to the command with its sign",
        )
        .range(0.0, 0.5)
        .tunable(),
        V::parameter(vr!(stroke), 0.8, "m", "Cylinder stroke").positive(),
        V::parameter(
            vr!(end_margin),
            0.02,
            "m",
            "Identification is frozen within this distance of an end stroke",
        )
        .non_negative()
        .display("mm"),
        V::boolean(
            vr!(identify),
            Causality::Parameter,
            Some(true),
            "False freezes the identification for the whole run",
        ),
        V::parameter(vr!(T), 0.02, "s", "Identification sampling interval T").positive(),
        V::parameter(
            vr!(tau_id0),
            1.0,
            "s",
            "Lower limit of the identification time constant; lambda0 = 1 - T/tau_id0 (90)",
        )
        .positive(),
        V::parameter(
            vr!(x_min),
            0.03,
            "1",
            "Small signal amplitude (command units; pressure in MPa); Gamma_max (89)",
        )
        .positive(),
        V::parameter(
            vr!(w_hp),
            3.0,
            "rad/s",
            "High-pass corner, pressure identifier",
        )
        .non_negative(),
        V::parameter(
            vr!(w_lp),
            20.0,
            "rad/s",
            "Low-pass corner (order 3), pressure identifier",
        )
        .positive(),
        V::parameter(
            vr!(w_hx),
            3.0,
            "rad/s",
            "High-pass corner, position identifier",
        )
        .non_negative(),
        V::parameter(
            vr!(w_lx),
            3.0,
            "rad/s",
            "Low-pass corner (order 2), position identifier",
        )
        .positive(),
        V::parameter(
            vr!(wv_id),
            100.0,
            "rad/s",
            "Valve natural frequency (data sheet) of the valve model (10) both identifiers see \
             as their input; 0 = off, the identifiers see the command",
        )
        .non_negative(),
        V::parameter(
            vr!(zv_id),
            0.7,
            "1",
            "Valve damping (data sheet) of the identifiers' valve model (10)",
        )
        .positive(),
        V::parameter(
            vr!(Kx),
            0.15,
            "m/s",
            "Model: velocity gain Kx per unit u (fixed mode; start of the identification)",
        )
        .positive(),
        V::parameter(
            vr!(w0),
            20.0,
            "rad/s",
            "Model: resonance frequency (fixed mode; start of the identification)",
        )
        .positive(),
        V::parameter(
            vr!(z0),
            0.1,
            "1",
            "Model: resonance damping (fixed mode; start of the identification)",
        )
        .non_negative(),
        V::parameter(
            vr!(Kp1),
            7.5e5,
            "Pa.s",
            "Model: pressure gain Kp1 per unit u (fixed mode; start of the identification)",
        )
        .positive()
        .display("MPa.s"),
        V::parameter(
            vr!(Kp2),
            0.0,
            "Pa",
            "Model: pressure gain Kp2 per unit u (fixed mode; start of the identification)",
        )
        .display("MPa"),
    ]
}
