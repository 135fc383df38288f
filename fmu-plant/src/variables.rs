//! The variable table of CranePlant: the one declaration of each variable,
//! from which the value-reference constants (`vr`), the model description,
//! the run-time checks, the documentation and the C header follow.

use crane_model::{Parameter, parameter};
use modeldesc::{Causality, DependencyKind, Variable as V};

/// The items of the `model` enumeration, values 1, 2.
pub const VARIANTS: &[(&str, &str)] = &[
    (
        "linear",
        "Linear 8-state model of report 2.2, exact ZOH (12)-(21)",
    ),
    (
        "nonlinear",
        "Nonlinear plant: orifice valve (7), dead band, end stops, obstacle; docs/model.md 3",
    ),
];

/// The range of the valve command `u`: |u| <= U_MAX.
pub const U_MAX: f64 = 10.0;
/// The range of the external force `f`: |f| <= F_MAX (N).
pub const F_MAX: f64 = 1e10;

// Value references by kind, the rows in value-reference order (gaps are
// free; a number once published stays):
//     0-1    inputs: valve command u, external force f
//    10-22   outputs: measurements xp, pLe, aL, the other states, the contact
//            and end-stop forces, the integrator's steps, the deflection
//    50-63   the plant's parameters (both variants), initial position xp0
//   100-114  the variant, and the nonlinear plant: supply and tank, dead
//            volumes, static load, overlap, orifice law, pump flow, end
//            stops, obstacle
//   115-119  sensor noise (both variants), the variant's integer alias
//   120      nonlinear: cavitation
//   170-171  nonlinear: load-holding valves
modeldesc::variables! {
    u = 0 => V::input(
        0.0,
        "1",
        "Valve command, normalized; |u| <= 1 is the valve's range",
    )
    .range(-U_MAX, U_MAX); // the linear model is linear beyond |u| = 1; ten times the range
    f = 1 => V::input(
        0.0,
        "N",
        "External force on the load; positive pushes the load toward -x (2)",
    )
    .range(-F_MAX, F_MAX); // forces: up to the weight of 1e6 t
    xp = 10 => V::output("m", "Piston position xP, measurement y1 (16)").display("mm");
    pLe = 11 => V::output(
        "Pa",
        "Effective load pressure p1 - (A2/A1) p2, measurement y2 (17)",
    )
    .display("MPa");
    aL = 12 => V::output("m/s2", "Load acceleration, measurement y3 (18)")
        // aL = (... - f)/M2 (2)(18): f feeds through, times -1/M2 (tunable).
        .feeds_through(&[("f", DependencyKind::Tunable)]);
    xL = 13 => V::output("m", "Load position xL, referred to the cylinder").display("mm");
    vp = 14 => V::output("m/s", "Piston velocity");
    vL = 15 => V::output("m/s", "Load velocity");
    p1 = 16 => V::output(
        "Pa",
        "Chamber 1 pressure (linear model: deviation from the operating point; nonlinear: \
         absolute)",
    )
    .display("MPa");
    p2 = 17 => V::output(
        "Pa",
        "Chamber 2 pressure (linear model: deviation from the operating point; nonlinear: \
         absolute)",
    )
    .display("MPa");
    xv = 18 => V::output(
        "1",
        "Valve spool position, normalized (nonlinear: saturated, |xv| <= 1)",
    );
    f_contact = 19 => V::output(
        "N",
        "Nonlinear: contact force of the obstacle on the load (>= 0; 0 in the linear model)",
    )
    .display("kN");
    f_stop = 20 => V::output(
        "N",
        "Nonlinear: end-stop force on the piston, +x positive (0 in the linear model)",
    )
    .display("kN");
    n_steps = 21 => V::integer(
        Causality::Output,
        None,
        "Nonlinear: accepted integrator steps in the last doStep (0 in the linear model)",
    );
    deflection = 22 => V::output(
        "m",
        "Arm deflection xP - xL under the load's force (1)(2): what the controller's \
         deformation_hat estimates",
    )
    .display("mm");
    A1 = 50 => parameter(Parameter::A1);
    A2 = 51 => parameter(Parameter::A2);
    l = 52 => parameter(Parameter::L);
    beta = 53 => parameter(Parameter::Beta);
    M1 = 54 => parameter(Parameter::M1);
    // tunable for load changes: the plant retunes its model
    M2 = 55 => parameter(Parameter::M2).tunable();
    K = 56 => parameter(Parameter::K);
    B = 57 => parameter(Parameter::B);
    Bp = 58 => parameter(Parameter::Bp);
    Kq = 59 => parameter(Parameter::Kq);
    Kc = 60 => parameter(Parameter::Kc);
    wv = 61 => parameter(Parameter::Wv);
    zv = 62 => parameter(Parameter::Zv);
    xp0 = 63 => V::parameter(0.4, "m", "Initial piston position, 0 <= xp0 <= l")
        .range(0.0, 20.0) // the longest stroke l
        .display("mm");
    model = 100 => V::enumeration(
        "CranePlant.Variant",
        VARIANTS,
        1,
        "Which plant: linear (deviation pressures) or nonlinear (absolute pressures)",
    );
    ps = 101 => V::parameter(25e6, "Pa", "Nonlinear: supply pressure, absolute")
        .range(1e5, 1e9) // pressures: 1 bar .. 10 000 bar
        .display("MPa");
    pt = 102 => V::parameter(0.0, "Pa", "Nonlinear: tank pressure, absolute; pt < ps")
        .range(0.0, 1e9)
        .display("MPa");
    V01 = 103 => V::parameter(
        1e-4,
        "m3",
        "Nonlinear: dead volume of chamber 1, V1 = V01 + A1 xP",
    )
    .range(1e-9, 10.0) // volumes: 1 mm3 .. 10 m3
    .display("l");
    V02 = 104 => V::parameter(
        1e-4,
        "m3",
        "Nonlinear: dead volume of chamber 2, V2 = V02 + A2 (l - xP)",
    )
    .range(1e-9, 10.0)
    .display("l");
    F0 = 105 => V::parameter(
        48107.5,
        "N",
        "Nonlinear: static load on the load mass (gravity of boom and load), toward -x; default \
         (A1 - A2)(ps + pt)/2, the valve's leakage equilibrium",
    )
    .range(-1e10, 1e10)
    .display("kN");
    overlap = 106 => V::parameter(
        0.05,
        "1",
        "Nonlinear: spool overlap (dead band), fraction of the spool's range",
    )
    .range(0.0, 0.9);
    dp_reg = 107 => V::parameter(
        1e5,
        "Pa",
        "Nonlinear: regularization pressure of the orifice law (7) near dp = 0",
    )
    .range(1.0, 1e8)
    .display("MPa");
    q_pump = 108 => V::parameter(
        2.0e-3,
        "m3/s",
        "Nonlinear: largest pump flow; supply flow demanded beyond it is not delivered",
    )
    .range(1e-7, 10.0) // flows: 6 ml/min .. 600 000 l/min
    .display("l/min");
    // contact stiffness 1 N/m .. 1e16 N/m (beyond steel on steel), damping up to 1e12 N.s/m
    k_stop = 109 => V::parameter(
        1e9,
        "N/m",
        "Nonlinear: end-stop stiffness at xP = 0 and xP = l",
    )
    .range(1.0, 1e16);
    d_stop = 110 => V::parameter(1e6, "N.s/m", "Nonlinear: end-stop damping").range(0.0, 1e12);
    obstacle = 111 => V::boolean(
        Causality::Parameter,
        Some(false),
        "Nonlinear: an obstacle under the load at xL = x_obstacle",
    );
    x_obstacle = 112 => V::parameter(
        0.3,
        "m",
        "Nonlinear: load position xL below which the obstacle is in contact",
    )
    .range(-20.0, 20.0) // within a stroke of the cylinder
    .display("mm");
    k_obstacle = 113 => V::parameter(
        4.81075e6,
        "N/m",
        "Nonlinear: obstacle stiffness; default F0/1 cm (the default load deforms it 1 cm)",
    )
    .range(1.0, 1e16);
    d_obstacle = 114 => V::parameter(3.2e5, "N.s/m", "Nonlinear: obstacle damping")
        .range(0.0, 1e12);
    sigma_xp = 115 => V::parameter(
        0.0,
        "m",
        "Standard deviation of white noise on xp, per communication point, both variants (0: none)",
    )
    .range(0.0, 1.0) // noise: up to a stroke, the supply pressure, 1000 g
    .display("mm");
    sigma_pLe = 116 => V::parameter(
        0.0,
        "Pa",
        "Standard deviation of white noise on pLe, per communication point, both \
         variants (0: none)",
    )
    .range(0.0, 1e9)
    .display("MPa");
    sigma_aL = 117 => V::parameter(
        0.0,
        "m/s2",
        "Standard deviation of white noise on aL, per communication point, both variants (0: none)",
    )
    .range(0.0, 1e4);
    seed = 118 => V::integer(
        Causality::Parameter,
        Some(1),
        "Seed of the sensor noise (both variants); the same seed gives the same sequence, \
         fmi2Reset restarts it",
    );
    model_code = 119 => V::enumeration_alias("model", VARIANTS);
    p_cav = 120 => V::parameter(
        1e5,
        "Pa",
        "Nonlinear: cavitation; below this absolute pressure the oil's effective bulk modulus \
         falls smoothly toward 0 (air and vapour come out of solution), so a chamber drawn empty \
         stays near 0 instead of going negative",
    )
    .range(1.0, 1e8)
    .display("MPa");
    load_holding = 170 => V::boolean(
        Causality::Parameter,
        Some(false),
        "Nonlinear: load-holding valves, a pilot-operated check valve between each service port \
         and its chamber: flow into a chamber passes, flow out only as far as the spool's opening \
         toward that chamber's drain pilots it open, so a closed valve's leakage cannot let the \
         load creep (off: the plant linearizes to the linear model)",
    );
    pilot_opening = 171 => V::parameter(
        0.01,
        "1",
        "Nonlinear: spool opening beyond the overlap at which the pilot has fully opened a \
         load-holding check valve (pilot ratio expressed as opening); partly open below it, \
         3 s^2 - 2 s^3 of s = opening / pilot_opening",
    )
    .range(1e-6, 0.5);
}
