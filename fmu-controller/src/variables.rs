//! The variable table of CraneController: the one declaration of each
//! variable, from which the value-reference constants (`vr`), the model
//! description, the run-time checks, the documentation and the C header
//! follow.

use crane_model::{Parameter, parameter};
use modeldesc::{Causality, Rows, Variable as V, units};

use crate::identification::FilterCorners;
use crate::lqg::Weights;
use crate::rls::RlsSettings;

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
        "Identification from t = 0 under P control; the PID type with the identified model from \
         t_adapt",
    ),
    (
        "lqg",
        "LQG with integral action (28)-(40) in the structure of Fig. 7, designed from the plant \
         parameters A1 ... zv and the weights Q1, Q2, R1, R2",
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

/// The LQG design's states X (28)-(33), labelled as in the report, with
/// their names and SI units.
const STATE_LABELS: [&str; 9] = ["1", "2", "3", "4", "5", "6", "7", "8", "9"];
const STATE_NAMES: [&str; 9] = ["xp", "vp", "xL", "vL", "p1", "p2", "xv", "vv", "x9"];
const STATE_UNITS: [&str; 9] = ["m", "m/s", "m", "m/s", "Pa", "Pa", "1", "1/s", "m.s"];
/// The Kalman gain's rows: the states and the disturbance f (6.2).
const KBAR_ROWS: [&str; 10] = ["1", "2", "3", "4", "5", "6", "7", "8", "9", "f"];
/// The measurements y (16)-(18) and their units.
const MEASUREMENTS: [&str; 3] = ["xp", "pLe", "aL"];
const MEASUREMENT_UNITS: [&str; 3] = ["m", "Pa", "m/s2"];

// Value references by kind, the rows in value-reference order (gaps are
// free; a number once published stays):
//     0-4    the loop's inputs: reference xr, measurements xp, pLe, aL, freeze
//    10-28   the loop's outputs: command, active mode, identified model, the
//            identifiers' state, the PID type's gains K1, K3
//    50-69   settings of the control law and of the identification: mode,
//            feedback, t_adapt, the P and PID-type laws, command limit and
//            dead band, stroke, the identifiers' sampling, forgetting, filters
//    70-74   the given model (fixed mode; start of the identification)
//   200-201  the identifiers' valve model
//   250-253  the freeze at large commands; integer aliases of mode, feedback
//   300-312  the plant's parameters (LQG design, force estimate, Kpx start)
//   320-342  the LQG design's weights and noise intensities, lqg_aL
//   350-353  deformation compensation and the G_xp identifier
//   360-370  impact detection: settings 360-365, the reset input 370
//   380-385  impact, deformation and force estimates (outputs)
//   390-399  the LQG gain L and the reference gain l0 (outputs)
//   400-429  the Kalman gain K, 10 rows x 3 columns (outputs)
//   500-501  the pressure identifier's estimator, its integer alias
//   551-557  the force criterion's sensor noise, the load range, the load
//            estimate's prior and memory
//   560-564  the force criterion's threshold and floor, the impact's cause,
//            the load estimate and its standard deviation (outputs)
// So the identification's settings are at 50-69, 200-251 and 500-501, the
// impact detection's at 360-385 and 551-564.
modeldesc::variables! {
    // measurements and reference: positions within 1 km, pressures within
    // 100 000 bar, accelerations within 1e8 m/s2 (far beyond any crane)
    xr = 0 => V::input(0.4, "m", "Piston position reference")
        .range(-1e3, 1e3)
        .display("mm");
    xp = 1 => V::input(0.4, "m", "Measured piston position, plant output y1 (16)")
        .range(-1e3, 1e3)
        .display("mm");
    pLe = 2 => V::input(
        0.0,
        "Pa",
        "Measured effective load pressure, plant output y2 (17)",
    )
    .range(-1e10, 1e10)
    .display("MPa");
    aL = 3 => V::input(
        0.0,
        "m/s2",
        "Measured load acceleration, plant output y3 (18)",
    )
    .range(-1e8, 1e8);
    freeze = 4 => V::boolean(
        Causality::Input,
        Some(false),
        "True freezes the identification (a_t = 0), e.g. in known nonlinear regions",
    );
    u = 10 => V::output(
        "1",
        "Valve command: limited to u_max, then dead-band compensated",
    );
    u_limited = 11 => V::output(
        "1",
        "Limited command before dead-band compensation; the identifiers' input",
    );
    active_mode = 12 => V::integer(
        Causality::Output,
        None,
        "Active controller: 1 proportional, 2 PID type, 3 LQG",
    );
    Kx_hat = 13 => V::output("m/s", "Estimated velocity gain Kx per unit u (23)");
    w0_hat = 14 => V::output("rad/s", "Estimated resonance frequency (24)");
    z0_hat = 15 => V::output("1", "Estimated resonance damping (24)");
    Kp1_hat = 16 => V::output("Pa.s", "Estimated pressure gain Kp1 per unit u (24)")
        .display("MPa.s");
    Kp2_hat = 17 => V::output("Pa", "Estimated pressure gain Kp2 per unit u (24)").display("MPa");
    lambda_x = 18 => V::output("1", "Forgetting factor of the position identifier (85)");
    lambda_p = 19 => V::output("1", "Forgetting factor of the pressure identifier (85)");
    trace_Px = 20 => V::output(
        "1",
        "Covariance trace of the position identifier (<= Gamma_max)",
    );
    trace_Pp = 21 => V::output(
        "1",
        "Covariance trace of the pressure identifier (<= Gamma_max)",
    );
    w_idx = 22 => V::output(
        "1/s",
        "Identification bandwidth (1 - lambda_x)/T of the position identifier (80)",
    );
    w_idp = 23 => V::output(
        "1/s",
        "Identification bandwidth (1 - lambda_p)/T of the pressure identifier (80)",
    );
    K1 = 24 => V::output("1/m", "Gain K1 = wa/Kx (63)");
    K3 = 25 => V::output(
        "1",
        "Gain K3 (69): m/Pa with pressure feedback, s2 with acceleration feedback",
    );
    limited = 26 => V::boolean(
        Causality::Output,
        None,
        "True while the command is limited to u_max",
    );
    a_x = 27 => V::output(
        "1",
        "Dead-zone factor a_t of the position identifier (86); 0 when frozen",
    );
    a_p = 28 => V::output(
        "1",
        "Dead-zone factor a_t of the pressure identifier (86); 0 when frozen",
    );
    mode = 50 => V::enumeration(
        "CraneController.Mode",
        MODES,
        3,
        "Controller: proportional, fixed (PID type, given model), adaptive or lqg",
    );
    feedback = 51 => V::enumeration(
        "CraneController.Feedback",
        FEEDBACKS,
        1,
        "Damping feedback of F3: load pressure or load acceleration",
    );
    // Parameter ranges: what a controller of any hydraulic cylinder could
    // use. Frequencies 1e-3 .. 1e4 rad/s (a Nyquist check against T is
    // made with the other parameters), dampings 0.01 .. 10, gains finite
    // in every combination (K1 = wa/Kx <= 1e9), LQG weights 1e-12 .. 1e12.
    t_adapt = 52 => V::parameter(
        10.0,
        "s",
        "Adaptive mode: time at which the PID type takes over from P control",
    )
    .range(0.0, 1e9);
    KP = 53 => V::parameter(
        8.0,
        "1/m",
        "Gain of the proportional controller (also before t_adapt)",
    )
    .range(1e-6, 1e6)
    .tunable();
    wa = 54 => V::parameter(
        4.0,
        "rad/s",
        "Closed position loop frequency omega_a (54)(61)",
    )
    .range(1e-3, 1e3)
    .tunable();
    za = 55 => V::parameter(
        0.8,
        "1",
        "Closed position loop damping zeta_a; sets the overshoot (58)",
    )
    .range(1e-2, 10.0)
    .tunable();
    z0e = 56 => V::parameter(
        0.5,
        "1",
        "Resonance damping zeta_0e given by the feedback F3 (69)",
    )
    .range(1e-2, 10.0)
    .tunable();
    spread = 57 => V::parameter(
        8.0,
        "1",
        "F3 band-pass corners omega0/r and omega0*r (65); r > 1",
    )
    .min_bound(1.0, false)
    .max_bound(1e3)
    .tunable();
    u_max = 58 => V::parameter(0.9, "1", "Command limit, below the valve's saturation")
        .range(0.0, 1.0)
        .min_bound(0.0, false)
        .tunable();
    u_db = 59 => V::parameter(
        0.0,
        "1",
        "Dead-band compensation: added to the command with its sign",
    )
    .range(0.0, 0.5)
    .tunable();
    stroke = 60 => V::parameter(0.8, "m", "Cylinder stroke").range(1e-2, 20.0);
    end_margin = 61 => V::parameter(
        0.02,
        "m",
        "Identification is frozen within this distance of an end stroke",
    )
    .range(0.0, 10.0)
    .display("mm");
    identify = 62 => V::boolean(
        Causality::Parameter,
        Some(true),
        "False freezes the identification for the whole run",
    );
    T = 63 => V::parameter(
        RlsSettings::REPORT.sampling_interval,
        "s",
        "Identification sampling interval T",
    )
    .range(1e-4, 10.0);
    tau_id0 = 64 => V::parameter(
        RlsSettings::REPORT.tau_id0,
        "s",
        "Lower limit of the identification time constant; lambda0 = 1 - T/tau_id0 (90)",
    )
    .range(1e-4, 1e6);
    x_min = 65 => V::parameter(
        RlsSettings::REPORT.x_min,
        "1",
        "Small signal amplitude (command units; pressure in MPa); Gamma_max (89). Match it to the \
         excitation: adaptation slows as (signal/x_min)^2",
    )
    .range(1e-9, 1e3);
    w_hp = 66 => V::parameter(
        FilterCorners::REPORT.w_hp,
        "rad/s",
        "High-pass corner, pressure identifier",
    )
    .range(0.0, 1e4);
    w_lp = 67 => V::parameter(
        FilterCorners::REPORT.w_lp,
        "rad/s",
        "Low-pass corner (order 3), pressure identifier",
    )
    .range(1e-3, 1e4);
    w_hx = 68 => V::parameter(
        FilterCorners::REPORT.w_hx,
        "rad/s",
        "High-pass corner, position identifier",
    )
    .range(0.0, 1e4);
    w_lx = 69 => V::parameter(
        FilterCorners::REPORT.w_lx,
        "rad/s",
        "Low-pass corner (order 2), position identifier",
    )
    .range(1e-3, 1e4);
    Kx = 70 => V::parameter(
        0.15,
        "m/s",
        "Model: velocity gain Kx per unit u (fixed mode; start of the identification)",
    )
    .range(1e-6, 1e3);
    w0 = 71 => V::parameter(
        20.0,
        "rad/s",
        "Model: resonance frequency (fixed mode; start of the identification)",
    )
    .range(1e-2, 1e4);
    z0 = 72 => V::parameter(
        0.1,
        "1",
        "Model: resonance damping (fixed mode; start of the identification)",
    )
    .range(0.0, 10.0);
    Kp1 = 73 => V::parameter(
        7.5e5,
        "Pa.s",
        "Model: pressure gain Kp1 per unit u (fixed mode; start of the identification)",
    )
    .range(1.0, 1e12)
    .display("MPa.s");
    Kp2 = 74 => V::parameter(
        0.0,
        "Pa",
        "Model: pressure gain Kp2 per unit u (fixed mode; start of the identification)",
    )
    .range(-1e12, 1e12)
    .display("MPa");
    wv_id = 200 => V::parameter(
        100.0,
        "rad/s",
        "Valve natural frequency (data sheet) of the valve model (10) the pressure identifier sees \
         as its input; 0 = off, it sees the command",
    )
    .range(0.0, 1e4);
    zv_id = 201 => V::parameter(
        0.7,
        "1",
        "Valve damping (data sheet) of the identifiers' valve model (10)",
    )
    .range(1e-2, 10.0);
    u_id = 250 => V::parameter(
        0.0,
        "1",
        "Identification frozen while the limited command |u| is above this (the valve far open: \
         the nonlinear plant in motion differs from the plant at rest; 0.3 on the report's \
         experiment); 0 = off (a linear plant, or reference steps too frequent to leave time to \
         learn)",
    )
    .range(0.0, 10.0);
    t_id_hold = 251 => V::parameter(
        1.0,
        "s",
        "Identification stays frozen this long after |u| was above u_id, so the identifiers' \
         filters forget that segment",
    )
    .range(0.0, 1e6);
    mode_code = 252 => V::enumeration_alias("mode", MODES);
    feedback_code = 253 => V::enumeration_alias("feedback", FEEDBACKS);
    // The plant's parameters, for the LQG design, the force estimate and
    // the start of the Kpx identification; fixed (the design is made once).
    A1 = 300 => parameter(Parameter::A1);
    A2 = 301 => parameter(Parameter::A2);
    l = 302 => parameter(Parameter::L);
    beta = 303 => parameter(Parameter::Beta);
    M1 = 304 => parameter(Parameter::M1);
    M2 = 305 => parameter(Parameter::M2);
    K = 306 => parameter(Parameter::K);
    B = 307 => parameter(Parameter::B);
    Bp = 308 => parameter(Parameter::Bp);
    Kq = 309 => parameter(Parameter::Kq);
    Kc = 310 => parameter(Parameter::Kc);
    wv = 311 => parameter(Parameter::Wv);
    zv = 312 => parameter(Parameter::Zv);
    Q1 = 320 => Rows::family(
        "LQG: weights Q1 on X = (xp, vp, xL, vL, p1, p2, xv, vv, x9), design units cm, MPa \
         (35)(48)",
        &STATE_LABELS,
        |i| {
            V::parameter(
                Weights::REPORT.q1[i],
                "1",
                format!(
                    "LQG: weight Q1 on {}, design units cm, MPa (35)(48)",
                    STATE_NAMES[i]
                ),
            )
            .range(0.0, 1e12)
        },
    );
    Q2 = 329 => V::parameter(1.0, "1", "LQG: weight Q2 on u (35)(48)").range(1e-12, 1e12);
    R1 = 330 => Rows::family(
        "LQG: state noise intensities R1 on (xp, vp, xL, vL, p1, p2, xv, vv), design units cm, MPa \
         (40)(49)",
        &STATE_LABELS[..8],
        |i| {
            V::parameter(
                Weights::REPORT.r1[i],
                "1",
                format!(
                    "LQG: state noise intensity R1 on {}, design units cm, MPa (40)(49)",
                    STATE_NAMES[i]
                ),
            )
            .range(0.0, 1e12)
        },
    );
    R2 = 338 => Rows::family(
        "LQG: measurement noise intensities R2 on (xp, pLe, aL), design units cm, MPa (40)(49)",
        &MEASUREMENTS,
        |j| {
            V::parameter(
                Weights::REPORT.r2[j],
                "1",
                format!(
                    "LQG: measurement noise intensity R2 on {} ({}) (40)(49)",
                    MEASUREMENTS[j],
                    ["cm2", "MPa2", "(cm/s2)2; used with lqg_aL"][j]
                ),
            )
            .range(1e-12, 1e12)
        },
    );
    R1_f = 341 => V::parameter(
        Weights::REPORT.r1_f,
        "1",
        "LQG with deformation compensation: noise intensity of the disturbance state f, \
         kN2/s (6.2)",
    )
    .range(1e-12, 1e12);
    lqg_aL = 342 => V::boolean(
        Causality::Parameter,
        Some(false),
        "LQG: feed back the load acceleration aL besides xp and pLe",
    );
    deformation_compensation = 350 => V::boolean(
        Causality::Parameter,
        Some(false),
        "Add the deformation estimate to the piston reference: pLe/Kpx (98)(114) in PID-type \
         modes, f_hat/K (6.2) in LQG mode",
    );
    w_deformation = 351 => V::parameter(
        3.0,
        "rad/s",
        "Low-pass corner of the deformation estimate (98)",
    )
    .range(1e-3, 1e4);
    w_hd = 352 => V::parameter(
        3.0,
        "rad/s",
        "High-pass corner of the G_xp identifier (109)",
    )
    .range(0.0, 1e4);
    w_ld = 353 => V::parameter(
        20.0,
        "rad/s",
        "Low-pass corner (order 3) of the G_xp identifier (109)",
    )
    .range(1e-3, 1e4);
    impact_detection = 360 => V::boolean(
        Causality::Parameter,
        Some(true),
        "Impact detection (7): the high-passed aL above impact_threshold in a jump that no load in \
         [M2_min, M2_max] explains, or |f_impact_hat| above f_impact_threshold, stops the crane: \
         an active hold at the detection point that damps the load's ring (docs/model.md 9)",
    );
    w_impact = 361 => V::parameter(
        60.0,
        "rad/s",
        "High-pass corner on aL for the impact detection (7)",
    )
    .range(1e-3, 1e4);
    impact_threshold = 362 => V::parameter(
        crate::impact::DEFAULT_THRESHOLD,
        "m/s2",
        "Impact detection threshold on the high-passed aL",
    )
    .range(1e-6, 1e6);
    w_force = 363 => V::parameter(
        150.0,
        "rad/s",
        "Low-pass corner (order 3) of the contact-force estimate from (1)+(2); its delay \
         ~3/w_force against its noise",
    )
    .range(1e-3, 1e4);
    w_static = 364 => V::parameter(
        0.5,
        "rad/s",
        "Corner of the tracker of the static force before a contact",
    )
    .range(1e-3, 1e4);
    impact_force_threshold = 365 => V::parameter(
        crate::impact::DEFAULT_FORCE_FLOOR,
        "N",
        "Floor of the force criterion without noise (0 = criterion off): an impact when \
         |f_impact_hat| exceeds this + 6 standard deviations of the noise (impact_sigma_*) + what \
         any load in [M2_min, M2_max] and 0.2 (M1 |ap| + Bp |vp|) could explain \
         (f_impact_threshold; docs/model.md 9); any external force on the load (the plant's f, an \
         end stop) counts as a contact",
    )
    .range(0.0, 1e10)
    .display("kN");
    impact_reset = 370 => V::boolean(
        Causality::Input,
        Some(false),
        "True clears the impact latch (and disarms the detection while true)",
    );
    impact = 380 => V::boolean(
        Causality::Output,
        None,
        "True from an impact detection until impact_reset: the crane holds the piston at the \
         detection point",
    );
    f_impact_hat = 381 => V::output(
        "N",
        "Estimated contact force: the drop of A1 pLe - Bp vp - M1 ap - M2_hat aL ((1)+(2)) from \
         its value before the contact",
    )
    .display("kN");
    deformation_hat = 382 => V::output(
        "m",
        "Estimated deformation xp - xL: pLe/Kpx low-passed (98), or f_hat/K in LQG mode with \
         deformation compensation (6.2)",
    )
    .display("mm");
    Kpx_hat = 383 => V::output(
        "Pa/m",
        "Estimated Kpx = K/A1 (114) from the G_xp identifier (109)",
    );
    f_hat = 384 => V::output(
        "N",
        "Estimated static force on the load: the LQG observer's disturbance state (6.2), else \
         A1 pLe low-passed (97)",
    )
    .display("kN");
    aL_hp = 385 => V::output(
        "m/s2",
        "Load acceleration high-passed at w_impact: the impact detector's signal (7)",
    );
    Lbar = 390 => Rows::family(
        "LQG gain L (36) on X = (xp, vp, xL, vL, p1, p2, xv, vv, x9), SI; u = -L X + l0 xr (34)",
        &STATE_LABELS,
        |i| {
            V::output(
                units::per("1", STATE_UNITS[i]),
                format!(
                    "LQG gain L (36) on {}, SI; u = -L X + l0 xr (34)",
                    STATE_NAMES[i]
                ),
            )
        },
    );
    l0 = 399 => V::output("1/m", "LQG reference gain l0 of (34) = L_1 + L_3");
    Kbar = 400 => Rows::matrix(
        "Kalman gain K (39), SI, rows X = (xp, vp, xL, vL, p1, p2, xv, vv, x9) and f (6.2), \
         columns (xp, pLe, aL): dX/dt = ... + K (y - C X); row 9 is (-1, 0, 0)",
        &KBAR_ROWS,
        &MEASUREMENTS,
        |i, j| {
            let (state, unit) = match i {
                9 => (
                    "f (6.2; 0 without deformation compensation in LQG mode)",
                    "N",
                ),
                _ => (STATE_NAMES[i], STATE_UNITS[i]),
            };
            V::output(
                units::per(unit, &format!("{}.s", MEASUREMENT_UNITS[j])),
                format!(
                    "Kalman gain K (39), SI: dX/dt = ... + K (y - C X), row {state}, column {}{}",
                    MEASUREMENTS[j],
                    if i == 8 { "; row 9 is (-1, 0, 0)" } else { "" }
                ),
            )
        },
    );
    identification = 500 => V::enumeration(
        "CraneController.Identification",
        IDENTIFICATIONS,
        2,
        "Estimator of the pressure identifier: report (RLS) or iv (instrumental variables)",
    );
    identification_code = 501 => V::enumeration_alias("identification", IDENTIFICATIONS);
    impact_sigma_xp = 551 => V::parameter(
        crate::impact::DEFAULT_SIGMA[0],
        "m",
        "Sensor noise (standard deviation per sample) on xp that the force criterion's floor \
         allows for",
    )
    .range(0.0, 1.0)
    .display("mm");
    impact_sigma_pLe = 552 => V::parameter(
        crate::impact::DEFAULT_SIGMA[1],
        "Pa",
        "Sensor noise (standard deviation per sample) on pLe that the force criterion's floor \
         allows for",
    )
    .range(0.0, 1e8)
    .display("MPa");
    impact_sigma_aL = 553 => V::parameter(
        crate::impact::DEFAULT_SIGMA[2],
        "m/s2",
        "Sensor noise (standard deviation per sample) on aL that the force criterion's floor \
         allows for",
    )
    .range(0.0, 1e4);
    M2_min = 554 => V::parameter(
        crate::load::DEFAULT_MIN,
        "kg",
        "The lightest load the crane carries: the contact-force criterion takes any load in \
         [M2_min, M2_max] for no contact, so a load picked or dropped at any time raises no alarm; \
         F_min grows as M2/M2_min",
    )
    .range(1.0, 1e9);
    M2_max = 555 => V::parameter(
        crate::load::DEFAULT_MAX,
        "kg",
        "The heaviest load the crane carries (see M2_min)",
    )
    .range(1.0, 1e9);
    M2_prior_std = 556 => V::parameter(
        crate::load::DEFAULT_PRIOR_STD,
        "1",
        "Relative standard deviation of the parameter M2 as the prior of the load estimate M2_hat, \
         learnt on line from (1)+(2) in free motion",
    )
    .range(1e-6, 10.0);
    M2_memory = 557 => V::parameter(
        crate::load::DEFAULT_MEMORY,
        "s",
        "Memory of the load estimate M2_hat, in time of accelerating motion (it forgets only while \
         the load accelerates): a changed load is learnt anew within a few of these",
    )
    .range(1e-3, 1e6);
    f_impact_threshold = 560 => V::output(
        "N",
        "The force criterion's present threshold on |f_impact_hat|: the larger, over the load \
         range's ends M = M2_min and M2_max, of floor(M) + 0.2 (M1 |ap| + Bp |vp|) + the share of \
         the model's error bound the static-force tracker took up + what the load M explains on \
         f_impact_hat's side, widened for a load that changed within the filter's memory; floor(M) \
         is impact_force_threshold + 6 standard deviations of the noise at M (docs/model.md 9)",
    )
    .display("kN");
    f_impact_min = 561 => V::output(
        "N",
        "Detectability floor F_min: a contact force the force criterion sees even at the contact's \
         onset, floor (M2_hat + 3 M2_hat_std)/M2_min, for a load met in steady motion (while it \
         accelerates, the floor is higher by (M2_hat - M2_min) |aL| (M2_hat + 3 M2_hat_std)/M2_min)",
    )
    .display("kN");
    impact_cause = 562 => V::integer(
        Causality::Output,
        None,
        "What set the impact latch: 0 none, 1 the high-passed aL, 2 the contact-force estimate",
    );
    M2_hat = 563 => V::output(
        "kg",
        "Load estimate: M2 fitted on line to (1)+(2) in free motion, the parameter M2 its prior; \
         used by the contact-force estimate, its F_min and the hold",
    );
    M2_hat_std = 564 => V::output("kg", "Standard deviation of the load estimate M2_hat");
}
