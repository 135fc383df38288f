//! The variable table of CraneController: the one place each variable is
//! described. The XML, the run-time checks and the header derive from it.

use crane_model::{LoadMass, parameter_variables};
use modeldesc::{Causality, Variable as V, vr};

use crate::identification::FilterCorners;
use crate::rls::RlsSettings;
use crate::settings::PHYSICAL_VRS;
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
    (
        "lqg",
        "LQG with integral action (28)-(40) in the structure of Fig. 7, designed from the plant parameters A1 ... zv and the weights Q1, Q2, R1, R2",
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

pub const IDENTIFICATIONS: &[(&str, &str)] = &[
    (
        "report",
        "The report's RLS with adjustable forgetting (83)-(90); biased by noise on pLe",
    ),
    (
        "iv",
        "Recursive instrumental variables on the same state-variable filters, forgetting (85) and \
         Gamma_max (89), instruments from an auxiliary model driven by the command (Young): \
         consistent under sensor noise",
    ),
];

pub fn variables() -> Vec<V> {
    let out = Causality::Output;
    let mut v = vec![
        // measurements and reference: positions within 1 km, pressures within
        // 100 000 bar, accelerations within 1e8 m/s2 (far beyond any crane)
        V::input(vr!(xr), 0.4, "m", "Piston position reference")
            .range(-1e3, 1e3)
            .display("mm"),
        V::input(
            vr!(xp),
            0.4,
            "m",
            "Measured piston position, plant output y1 (16)",
        )
        .range(-1e3, 1e3)
        .display("mm"),
        V::input(
            vr!(pLe),
            0.0,
            "Pa",
            "Measured effective load pressure, plant output y2 (17)",
        )
        .range(-1e10, 1e10)
        .display("MPa"),
        V::input(
            vr!(aL),
            0.0,
            "m/s2",
            "Measured load acceleration, plant output y3 (18)",
        )
        .range(-1e8, 1e8),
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
            "Active controller: 1 proportional, 2 PID type, 3 LQG",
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
            "Controller: proportional, fixed (PID type, given model), adaptive or lqg",
        ),
        V::enumeration(
            vr!(feedback),
            "CraneController.Feedback",
            FEEDBACKS,
            1,
            "Damping feedback of F3: load pressure or load acceleration",
        ),
        // Parameter ranges: what a controller of any hydraulic cylinder could
        // use. Frequencies 1e-3 .. 1e4 rad/s (a Nyquist check against T is
        // made with the other parameters), dampings 0.01 .. 10, gains finite
        // in every combination (K1 = wa/Kx <= 1e9), LQG weights 1e-12 .. 1e12.
        V::parameter(
            vr!(t_adapt),
            10.0,
            "s",
            "Adaptive mode: time at which the PID type takes over from P control",
        )
        .range(0.0, 1e9),
        V::parameter(
            vr!(KP),
            8.0,
            "1/m",
            "Gain of the proportional controller (also before t_adapt)",
        )
        .range(1e-6, 1e6)
        .tunable(),
        V::parameter(
            vr!(wa),
            4.0,
            "rad/s",
            "Closed position loop frequency omega_a (54)(61)",
        )
        .range(1e-3, 1e3)
        .tunable(),
        V::parameter(
            vr!(za),
            0.8,
            "1",
            "Closed position loop damping zeta_a; sets the overshoot (58)",
        )
        .range(1e-2, 10.0)
        .tunable(),
        V::parameter(
            vr!(z0e),
            0.5,
            "1",
            "Resonance damping zeta_0e given by the feedback F3 (69)",
        )
        .range(1e-2, 10.0)
        .tunable(),
        V::parameter(
            vr!(spread),
            8.0,
            "1",
            "F3 band-pass corners omega0/r and omega0*r (65); r > 1",
        )
        .min_bound(1.0, false)
        .max_bound(1e3)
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
        V::parameter(vr!(stroke), 0.8, "m", "Cylinder stroke").range(1e-2, 20.0),
        V::parameter(
            vr!(end_margin),
            0.02,
            "m",
            "Identification is frozen within this distance of an end stroke",
        )
        .range(0.0, 10.0)
        .display("mm"),
        V::boolean(
            vr!(identify),
            Causality::Parameter,
            Some(true),
            "False freezes the identification for the whole run",
        ),
        V::parameter(
            vr!(T),
            RlsSettings::REPORT.sampling_interval,
            "s",
            "Identification sampling interval T",
        )
        .range(1e-4, 10.0),
        V::parameter(
            vr!(tau_id0),
            RlsSettings::REPORT.tau_id0,
            "s",
            "Lower limit of the identification time constant; lambda0 = 1 - T/tau_id0 (90)",
        )
        .range(1e-4, 1e6),
        V::parameter(
            vr!(x_min),
            RlsSettings::REPORT.x_min,
            "1",
            "Small signal amplitude (command units; pressure in MPa); Gamma_max (89). \
             Match it to the excitation: adaptation slows as (signal/x_min)^2",
        )
        .range(1e-9, 1e3),
        V::parameter(
            vr!(w_hp),
            FilterCorners::REPORT.w_hp,
            "rad/s",
            "High-pass corner, pressure identifier",
        )
        .range(0.0, 1e4),
        V::parameter(
            vr!(w_lp),
            FilterCorners::REPORT.w_lp,
            "rad/s",
            "Low-pass corner (order 3), pressure identifier",
        )
        .range(1e-3, 1e4),
        V::parameter(
            vr!(w_hx),
            FilterCorners::REPORT.w_hx,
            "rad/s",
            "High-pass corner, position identifier",
        )
        .range(0.0, 1e4),
        V::parameter(
            vr!(w_lx),
            FilterCorners::REPORT.w_lx,
            "rad/s",
            "Low-pass corner (order 2), position identifier",
        )
        .range(1e-3, 1e4),
        V::parameter(
            vr!(wv_id),
            100.0,
            "rad/s",
            "Valve natural frequency (data sheet) of the valve model (10) the pressure \
             identifier sees as its input; 0 = off, it sees the command",
        )
        .range(0.0, 1e4),
        V::parameter(
            vr!(zv_id),
            0.7,
            "1",
            "Valve damping (data sheet) of the identifiers' valve model (10)",
        )
        .range(1e-2, 10.0),
        V::parameter(
            vr!(u_id),
            0.0,
            "1",
            "Identification frozen while the limited command |u| is above this (the valve far \
             open: the nonlinear plant in motion differs from the plant at rest; 0.3 on the \
             report's experiment); 0 = off (a linear plant, or reference steps too frequent \
             to leave time to learn)",
        )
        .range(0.0, 10.0),
        V::parameter(
            vr!(t_id_hold),
            1.0,
            "s",
            "Identification stays frozen this long after |u| was above u_id, so the \
             identifiers' filters forget that segment",
        )
        .range(0.0, 1e6),
        V::integer(
            vr!(mode_code),
            Causality::Parameter,
            Some(0),
            "mode as a number, for importers that ignore Enumeration variables (libcosim): \
             0 = as mode says, 1 proportional, 2 fixed, 3 adaptive, 4 lqg",
        )
        .range(0.0, 4.0),
        V::integer(
            vr!(feedback_code),
            Causality::Parameter,
            Some(0),
            "feedback as a number, for importers that ignore Enumeration variables \
             (libcosim): 0 = as feedback says, 1 pressure, 2 acceleration",
        )
        .range(0.0, 2.0),
        V::enumeration(
            vr!(identification),
            "CraneController.Identification",
            IDENTIFICATIONS,
            2,
            "Estimator of the pressure identifier: report (RLS) or iv (instrumental variables)",
        ),
        V::integer(
            vr!(identification_code),
            Causality::Parameter,
            Some(0),
            "identification as a number, for importers that ignore Enumeration variables \
             (libcosim): 0 = as identification says, 1 report, 2 iv",
        )
        .range(0.0, 2.0),
        V::parameter(
            vr!(Kx),
            0.15,
            "m/s",
            "Model: velocity gain Kx per unit u (fixed mode; start of the identification)",
        )
        .range(1e-6, 1e3),
        V::parameter(
            vr!(w0),
            20.0,
            "rad/s",
            "Model: resonance frequency (fixed mode; start of the identification)",
        )
        .range(1e-2, 1e4),
        V::parameter(
            vr!(z0),
            0.1,
            "1",
            "Model: resonance damping (fixed mode; start of the identification)",
        )
        .range(0.0, 10.0),
        V::parameter(
            vr!(Kp1),
            7.5e5,
            "Pa.s",
            "Model: pressure gain Kp1 per unit u (fixed mode; start of the identification)",
        )
        .range(1.0, 1e12)
        .display("MPa.s"),
        V::parameter(
            vr!(Kp2),
            0.0,
            "Pa",
            "Model: pressure gain Kp2 per unit u (fixed mode; start of the identification)",
        )
        .range(-1e12, 1e12)
        .display("MPa"),
    ];
    // The plant's parameters, for the LQG design, the force estimate and
    // the start of the Kpx identification; fixed (the design is made once).
    v.extend(parameter_variables(&PHYSICAL_VRS, LoadMass::Fixed));
    v.extend([
        V::parameter(vr!(Q1_1), 0.0, "1", "LQG: weight Q1 on xp, design units cm, MPa (35)(48)").range(0.0, 1e12),
        V::parameter(vr!(Q1_2), 0.0, "1", "LQG: weight Q1 on vp, design units cm, MPa (35)(48)").range(0.0, 1e12),
        V::parameter(vr!(Q1_3), 0.4, "1", "LQG: weight Q1 on xL, design units cm, MPa (35)(48)").range(0.0, 1e12),
        V::parameter(vr!(Q1_4), 0.04, "1", "LQG: weight Q1 on vL, design units cm, MPa (35)(48)").range(0.0, 1e12),
        V::parameter(vr!(Q1_5), 0.0, "1", "LQG: weight Q1 on p1 (MPa), design units cm, MPa (35)(48)").range(0.0, 1e12),
        V::parameter(vr!(Q1_6), 0.0, "1", "LQG: weight Q1 on p2 (MPa), design units cm, MPa (35)(48)").range(0.0, 1e12),
        V::parameter(vr!(Q1_7), 0.0, "1", "LQG: weight Q1 on xv, design units cm, MPa (35)(48)").range(0.0, 1e12),
        V::parameter(vr!(Q1_8), 0.0, "1", "LQG: weight Q1 on vv, design units cm, MPa (35)(48)").range(0.0, 1e12),
        V::parameter(vr!(Q1_9), 1.0, "1", "LQG: weight Q1 on x9 = integral of xr - xp, design units cm, MPa (35)(48)").range(0.0, 1e12),
        V::parameter(vr!(Q2), 1.0, "1", "LQG: weight Q2 on u (35)(48)").range(1e-12, 1e12),
        V::parameter(vr!(R1_1), 0.01, "1", "LQG: state noise intensity R1 on xp, design units cm, MPa (40)(49)").range(0.0, 1e12),
        V::parameter(vr!(R1_2), 0.0, "1", "LQG: state noise intensity R1 on vp, design units cm, MPa (40)(49)").range(0.0, 1e12),
        V::parameter(vr!(R1_3), 0.01, "1", "LQG: state noise intensity R1 on xL, design units cm, MPa (40)(49)").range(0.0, 1e12),
        V::parameter(vr!(R1_4), 1.0, "1", "LQG: state noise intensity R1 on vL, design units cm, MPa (40)(49)").range(0.0, 1e12),
        V::parameter(vr!(R1_5), 0.0, "1", "LQG: state noise intensity R1 on p1 (MPa), design units cm, MPa (40)(49)").range(0.0, 1e12),
        V::parameter(vr!(R1_6), 0.0, "1", "LQG: state noise intensity R1 on p2 (MPa), design units cm, MPa (40)(49)").range(0.0, 1e12),
        V::parameter(vr!(R1_7), 0.0, "1", "LQG: state noise intensity R1 on xv, design units cm, MPa (40)(49)").range(0.0, 1e12),
        V::parameter(vr!(R1_8), 0.0, "1", "LQG: state noise intensity R1 on vv, design units cm, MPa (40)(49)").range(0.0, 1e12),
        V::parameter(vr!(R2_xp), 0.0001, "1", "LQG: measurement noise intensity R2 on xp (cm2) (40)(49)").range(1e-12, 1e12),
        V::parameter(vr!(R2_pLe), 10.0, "1", "LQG: measurement noise intensity R2 on pLe (MPa2) (40)(49)").range(1e-12, 1e12),
        V::parameter(vr!(R2_aL), 1.0, "1", "LQG: measurement noise intensity R2 on aL ((cm/s2)2; used with lqg_aL) (40)(49)").range(1e-12, 1e12),
        V::parameter(vr!(R1_f), 1.0e2, "1", "LQG with deformation compensation: noise intensity of the disturbance state f, kN2/s (6.2)").range(1e-12, 1e12),
        V::boolean(vr!(lqg_aL), Causality::Parameter, Some(false), "LQG: feed back the load acceleration aL besides xp and pLe"),
        V::boolean(vr!(deformation_compensation), Causality::Parameter, Some(false), "Add the deformation estimate to the piston reference: pLe/Kpx (98)(114) in PID-type modes, f_hat/K (6.2) in LQG mode"),
        V::parameter(vr!(w_deformation), 3.0, "rad/s", "Low-pass corner of the deformation estimate (98)").range(1e-3, 1e4),
        V::parameter(vr!(w_hd), 3.0, "rad/s", "High-pass corner of the G_xp identifier (109)").range(0.0, 1e4),
        V::parameter(vr!(w_ld), 20.0, "rad/s", "Low-pass corner (order 3) of the G_xp identifier (109)").range(1e-3, 1e4),
        V::boolean(vr!(impact_detection), Causality::Parameter, Some(true), "Impact detection (7): the high-passed aL above impact_threshold, or the contact-force estimate above its floor, closes the valve"),
        V::parameter(vr!(w_impact), 60.0, "rad/s", "High-pass corner on aL for the impact detection (7)").range(1e-3, 1e4),
        V::parameter(vr!(impact_threshold), crate::impact::DEFAULT_THRESHOLD, "m/s2", "Impact detection threshold on the high-passed aL").range(1e-6, 1e6),
        V::parameter(vr!(w_force), 150.0, "rad/s", "Low-pass corner (order 3) of the contact-force estimate from (1)+(2); its delay ~3/w_force against its noise").range(1e-3, 1e4),
        V::parameter(vr!(w_static), 0.5, "rad/s", "Corner of the tracker of the static force before a contact").range(1e-3, 1e4),
        V::parameter(vr!(impact_force_threshold), crate::impact::DEFAULT_FORCE_FLOOR, "N", "Floor of the force criterion without noise (0 = criterion off): an impact when |f_impact_hat| exceeds this + 6 standard deviations of the noise (impact_sigma_*) + impact_uncertainty times M2 |aL| + 0.2 (M1 |ap| + Bp |vp|) (docs/model.md 9); any external force on the load (the plant's f, an end stop) counts as a contact").range(0.0, 1e10).display("kN"),
        V::parameter(vr!(impact_uncertainty), crate::impact::DEFAULT_UNCERTAINTY, "1", "Relative uncertainty of the controller's M2 in the contact-force estimate: 0.55 covers loads of M2 +-50 % with a margin (a load beyond that: set M2, or impact_force_threshold = 0)").range(0.0, 0.95),
        V::parameter(vr!(impact_sigma_xp), crate::impact::DEFAULT_SIGMA[0], "m", "Sensor noise (standard deviation per sample) on xp that the force criterion's floor allows for").range(0.0, 1.0).display("mm"),
        V::parameter(vr!(impact_sigma_pLe), crate::impact::DEFAULT_SIGMA[1], "Pa", "Sensor noise (standard deviation per sample) on pLe that the force criterion's floor allows for").range(0.0, 1e8).display("MPa"),
        V::parameter(vr!(impact_sigma_aL), crate::impact::DEFAULT_SIGMA[2], "m/s2", "Sensor noise (standard deviation per sample) on aL that the force criterion's floor allows for").range(0.0, 1e4),
        V::boolean(vr!(impact_reset), Causality::Input, Some(false), "True clears the impact latch (and disarms the detection while true)"),
        V::boolean(vr!(impact), out, None, "True from an impact detection until impact_reset: the valve is closed"),
        V::output(vr!(f_impact_hat), "N", "Estimated contact force: the drop of A1 pLe - Bp vp - M1 ap - M2 aL ((1)+(2)) from its value before the contact").display("kN"),
        V::output(vr!(deformation_hat), "m", "Estimated deformation xp - xL: pLe/Kpx low-passed (98), or f_hat/K in LQG mode with deformation compensation (6.2)").display("mm"),
        V::output(vr!(Kpx_hat), "Pa/m", "Estimated Kpx = K/A1 (114) from the G_xp identifier (109)"),
        V::output(vr!(f_hat), "N", "Estimated static force on the load: the LQG observer's disturbance state (6.2), else A1 pLe low-passed (97)").display("kN"),
        V::output(vr!(aL_hp), "m/s2", "Load acceleration high-passed at w_impact: the impact detector's signal (7)"),
        V::output(vr!(f_impact_threshold), "N", "The force criterion's present threshold on |f_impact_hat|: floor + impact_uncertainty (M2 |aL| + M1 |ap| + Bp |vp|)").display("kN"),
        V::output(vr!(f_impact_min), "N", "Detectability floor F_min: a contact force the force criterion sees even at the contact's onset, floor / (1 - impact_uncertainty)").display("kN"),
        V::integer(vr!(impact_cause), out, None, "What set the impact latch: 0 none, 1 the high-passed aL, 2 the contact-force estimate"),
        V::output(vr!(Lbar_1), "1", "LQG gain L (36) on xp, SI (1/m); u = -L X + l0 xr (34)"),
        V::output(vr!(Lbar_2), "1", "LQG gain L (36) on vp, SI (s/m); u = -L X + l0 xr (34)"),
        V::output(vr!(Lbar_3), "1", "LQG gain L (36) on xL, SI (1/m); u = -L X + l0 xr (34)"),
        V::output(vr!(Lbar_4), "1", "LQG gain L (36) on vL, SI (s/m); u = -L X + l0 xr (34)"),
        V::output(vr!(Lbar_5), "1", "LQG gain L (36) on p1, SI (1/Pa); u = -L X + l0 xr (34)"),
        V::output(vr!(Lbar_6), "1", "LQG gain L (36) on p2, SI (1/Pa); u = -L X + l0 xr (34)"),
        V::output(vr!(Lbar_7), "1", "LQG gain L (36) on xv, SI (1 (per unit spool)); u = -L X + l0 xr (34)"),
        V::output(vr!(Lbar_8), "1", "LQG gain L (36) on vv, SI (s); u = -L X + l0 xr (34)"),
        V::output(vr!(Lbar_9), "1", "LQG gain L (36) on x9, SI (1/(m.s)); u = -L X + l0 xr (34)"),
        V::output(vr!(l0), "1/m", "LQG reference gain l0 of (34) = L_1 + L_3"),
        V::output(vr!(Kbar_1_xp), "1", "Kalman gain K (39), SI: row xp, column xp; row 9 is (-1, 0, 0)"),
        V::output(vr!(Kbar_1_pLe), "1", "Kalman gain K (39), SI: row xp, column pLe; row 9 is (-1, 0, 0)"),
        V::output(vr!(Kbar_1_aL), "1", "Kalman gain K (39), SI: row xp, column aL; row 9 is (-1, 0, 0)"),
        V::output(vr!(Kbar_2_xp), "1", "Kalman gain K (39), SI: row vp, column xp; row 9 is (-1, 0, 0)"),
        V::output(vr!(Kbar_2_pLe), "1", "Kalman gain K (39), SI: row vp, column pLe; row 9 is (-1, 0, 0)"),
        V::output(vr!(Kbar_2_aL), "1", "Kalman gain K (39), SI: row vp, column aL; row 9 is (-1, 0, 0)"),
        V::output(vr!(Kbar_3_xp), "1", "Kalman gain K (39), SI: row xL, column xp; row 9 is (-1, 0, 0)"),
        V::output(vr!(Kbar_3_pLe), "1", "Kalman gain K (39), SI: row xL, column pLe; row 9 is (-1, 0, 0)"),
        V::output(vr!(Kbar_3_aL), "1", "Kalman gain K (39), SI: row xL, column aL; row 9 is (-1, 0, 0)"),
        V::output(vr!(Kbar_4_xp), "1", "Kalman gain K (39), SI: row vL, column xp; row 9 is (-1, 0, 0)"),
        V::output(vr!(Kbar_4_pLe), "1", "Kalman gain K (39), SI: row vL, column pLe; row 9 is (-1, 0, 0)"),
        V::output(vr!(Kbar_4_aL), "1", "Kalman gain K (39), SI: row vL, column aL; row 9 is (-1, 0, 0)"),
        V::output(vr!(Kbar_5_xp), "1", "Kalman gain K (39), SI: row p1, column xp; row 9 is (-1, 0, 0)"),
        V::output(vr!(Kbar_5_pLe), "1", "Kalman gain K (39), SI: row p1, column pLe; row 9 is (-1, 0, 0)"),
        V::output(vr!(Kbar_5_aL), "1", "Kalman gain K (39), SI: row p1, column aL; row 9 is (-1, 0, 0)"),
        V::output(vr!(Kbar_6_xp), "1", "Kalman gain K (39), SI: row p2, column xp; row 9 is (-1, 0, 0)"),
        V::output(vr!(Kbar_6_pLe), "1", "Kalman gain K (39), SI: row p2, column pLe; row 9 is (-1, 0, 0)"),
        V::output(vr!(Kbar_6_aL), "1", "Kalman gain K (39), SI: row p2, column aL; row 9 is (-1, 0, 0)"),
        V::output(vr!(Kbar_7_xp), "1", "Kalman gain K (39), SI: row xv, column xp; row 9 is (-1, 0, 0)"),
        V::output(vr!(Kbar_7_pLe), "1", "Kalman gain K (39), SI: row xv, column pLe; row 9 is (-1, 0, 0)"),
        V::output(vr!(Kbar_7_aL), "1", "Kalman gain K (39), SI: row xv, column aL; row 9 is (-1, 0, 0)"),
        V::output(vr!(Kbar_8_xp), "1", "Kalman gain K (39), SI: row vv, column xp; row 9 is (-1, 0, 0)"),
        V::output(vr!(Kbar_8_pLe), "1", "Kalman gain K (39), SI: row vv, column pLe; row 9 is (-1, 0, 0)"),
        V::output(vr!(Kbar_8_aL), "1", "Kalman gain K (39), SI: row vv, column aL; row 9 is (-1, 0, 0)"),
        V::output(vr!(Kbar_9_xp), "1", "Kalman gain K (39), SI: row x9, column xp; row 9 is (-1, 0, 0)"),
        V::output(vr!(Kbar_9_pLe), "1", "Kalman gain K (39), SI: row x9, column pLe; row 9 is (-1, 0, 0)"),
        V::output(vr!(Kbar_9_aL), "1", "Kalman gain K (39), SI: row x9, column aL; row 9 is (-1, 0, 0)"),
        V::output(vr!(Kbar_f_xp), "1", "Kalman gain K (39), SI: row f (6.2; 0 without deformation compensation in LQG mode), column xp"),
        V::output(vr!(Kbar_f_pLe), "1", "Kalman gain K (39), SI: row f (6.2; 0 without deformation compensation in LQG mode), column pLe"),
        V::output(vr!(Kbar_f_aL), "1", "Kalman gain K (39), SI: row f (6.2; 0 without deformation compensation in LQG mode), column aL"),
    ]);
    v
}
