//! Value references of CraneController, one constant per variable, named as
//! the variable is. The variable table (`variables.rs`) uses these through
//! `vr!`, and the C header shows them as `CraneController_vr_<name>`.
#![allow(non_upper_case_globals)]

// Inputs
/// Piston position reference (m).
pub const xr: u32 = 0;
/// Measured piston position (m), the plant's y1 (16).
pub const xp: u32 = 1;
/// Measured effective load pressure (Pa), the plant's y2 (17).
pub const pLe: u32 = 2;
/// Measured load acceleration (m/s2), the plant's y3 (18).
pub const aL: u32 = 3;
/// Boolean: true freezes the identification (a_t = 0) from outside.
pub const freeze: u32 = 4;

// Outputs
/// Valve command after limit and dead-band compensation (1).
pub const u: u32 = 10;
/// Limited command before dead-band compensation: what the identifiers see (1).
pub const u_limited: u32 = 11;
/// Integer: the active controller, 1 = proportional, 2 = PID type.
pub const active_mode: u32 = 12;
/// Estimated velocity gain Kx (m/s per unit u), (23).
pub const Kx_hat: u32 = 13;
/// Estimated resonance frequency omega0 (rad/s), (24).
pub const w0_hat: u32 = 14;
/// Estimated resonance damping zeta0 (1), (24).
pub const z0_hat: u32 = 15;
/// Estimated pressure gain Kp1 (Pa.s per unit u), (24).
pub const Kp1_hat: u32 = 16;
/// Estimated pressure gain Kp2 (Pa per unit u), (24).
pub const Kp2_hat: u32 = 17;
/// Forgetting factor of the position identifier (85).
pub const lambda_x: u32 = 18;
/// Forgetting factor of the pressure identifier (85).
pub const lambda_p: u32 = 19;
/// Covariance trace of the position identifier.
pub const trace_Px: u32 = 20;
/// Covariance trace of the pressure identifier.
pub const trace_Pp: u32 = 21;
/// Identification bandwidth (1 - lambda_x)/T of the position identifier (1/s), (80).
pub const w_idx: u32 = 22;
/// Identification bandwidth (1 - lambda_p)/T of the pressure identifier (1/s), (80).
pub const w_idp: u32 = 23;
/// Gain K1 = wa/Kx (1/m), (63).
pub const K1: u32 = 24;
/// Gain K3 (m/Pa, or s2 with acceleration feedback), (69).
pub const K3: u32 = 25;
/// Boolean: the command is limited to u_max in this step.
pub const limited: u32 = 26;
/// Dead-zone factor a_t of the position identifier (86); 0 when frozen.
pub const a_x: u32 = 27;
/// Dead-zone factor a_t of the pressure identifier (86); 0 when frozen.
pub const a_p: u32 = 28;

// Parameters: control
/// Enumeration: 1 proportional, 2 fixed, 3 adaptive.
pub const mode: u32 = 50;
/// Enumeration: 1 pressure, 2 acceleration feedback in F3.
pub const feedback: u32 = 51;
/// Time at which the adaptive regulator takes over (s).
pub const t_adapt: u32 = 52;
/// Gain of the proportional controller (1/m).
pub const KP: u32 = 53;
/// Closed position loop frequency omega_a (rad/s), (54)(61).
pub const wa: u32 = 54;
/// Closed position loop damping zeta_a (1), (54)(61).
pub const za: u32 = 55;
/// Desired resonance damping zeta_0e (1), (69).
pub const z0e: u32 = 56;
/// Band-pass spread r of F3: omega31 = omega0/r, omega32 = omega0 r (1), (65).
pub const spread: u32 = 57;
/// Command limit (1), below the valve's saturation.
pub const u_max: u32 = 58;
/// Dead-band compensation added to the command (1).
pub const u_db: u32 = 59;
/// Cylinder stroke (m).
pub const stroke: u32 = 60;
/// Identification is frozen within this distance of the end strokes (m).
pub const end_margin: u32 = 61;

// Parameters: identification
/// Boolean: false freezes the identification for the whole run.
pub const identify: u32 = 62;
/// Identification sampling interval T (s).
pub const T: u32 = 63;
/// Lower limit of the identification time constant tau_id0 (s), (90).
pub const tau_id0: u32 = 64;
/// Small signal amplitude x_min (1), (89).
pub const x_min: u32 = 65;
/// High-pass corner of the pressure identifier (rad/s).
pub const w_hp: u32 = 66;
/// Low-pass corner of the pressure identifier (rad/s).
pub const w_lp: u32 = 67;
/// High-pass corner of the position identifier (rad/s).
pub const w_hx: u32 = 68;
/// Low-pass corner of the position identifier (rad/s).
pub const w_lx: u32 = 69;

// Parameters: the model (fixed mode; start of the identification)
/// Velocity gain Kx (m/s per unit u).
pub const Kx: u32 = 70;
/// Resonance frequency omega0 (rad/s).
pub const w0: u32 = 71;
/// Resonance damping zeta0 (1).
pub const z0: u32 = 72;
/// Pressure gain Kp1 (Pa.s per unit u).
pub const Kp1: u32 = 73;
/// Pressure gain Kp2 (Pa per unit u).
pub const Kp2: u32 = 74;

// Parameters: the valve model the identifiers see (200-249: identification)
/// Valve natural frequency of the pressure identifier's valve model (rad/s), (10); 0 = off.
pub const wv_id: u32 = 200;
/// Valve damping of the pressure identifier's valve model (1), (10).
pub const zv_id: u32 = 201;

// Parameters: when the identifiers learn (250-299)
/// Identification frozen while |u| exceeds this (1); 0 = off.
pub const u_id: u32 = 250;
/// Identification frozen this long after |u| was above u_id (s).
pub const t_id_hold: u32 = 251;

// Integer aliases of the enumerations, for importers that ignore
// Enumeration variables (libcosim); 0 = as the enumeration says.
/// `mode` as a number: 1 proportional, 2 fixed, 3 adaptive, 4 lqg.
pub const mode_code: u32 = 252;
/// `feedback` as a number: 1 pressure, 2 acceleration.
pub const feedback_code: u32 = 253;

// 300+: LQG (§3.1), deformation compensation (§6), impact detection (§7).
// Parameters: the plant's, same names and defaults as CranePlant's (docs/model.md), for the LQG design.
/// Piston area, bore side (m2).
pub const A1: u32 = 300;
/// Piston area, rod side (m2).
pub const A2: u32 = 301;
/// Chamber length (m).
pub const l: u32 = 302;
/// Bulk modulus (Pa).
pub const beta: u32 = 303;
/// Piston mass (kg).
pub const M1: u32 = 304;
/// Load mass referred to the cylinder (kg).
pub const M2: u32 = 305;
/// Structure stiffness referred to the cylinder (N/m).
pub const K: u32 = 306;
/// Structure damping (N.s/m).
pub const B: u32 = 307;
/// Piston friction (N.s/m).
pub const Bp: u32 = 308;
/// Valve flow gain (m3/s per unit u).
pub const Kq: u32 = 309;
/// Valve flow-pressure coefficient (m3/(s.Pa)).
pub const Kc: u32 = 310;
/// Valve natural frequency (rad/s).
pub const wv: u32 = 311;
/// Valve damping (1).
pub const zv: u32 = 312;
// LQG weights (35)(39)(40), diagonal, design units cm, MPa, kN.
pub const Q1_1: u32 = 320;
pub const Q1_2: u32 = 321;
pub const Q1_3: u32 = 322;
pub const Q1_4: u32 = 323;
pub const Q1_5: u32 = 324;
pub const Q1_6: u32 = 325;
pub const Q1_7: u32 = 326;
pub const Q1_8: u32 = 327;
pub const Q1_9: u32 = 328;
pub const Q2: u32 = 329;
pub const R1_1: u32 = 330;
pub const R1_2: u32 = 331;
pub const R1_3: u32 = 332;
pub const R1_4: u32 = 333;
pub const R1_5: u32 = 334;
pub const R1_6: u32 = 335;
pub const R1_7: u32 = 336;
pub const R1_8: u32 = 337;
pub const R2_xp: u32 = 338;
pub const R2_pLe: u32 = 339;
pub const R2_aL: u32 = 340;
/// Process noise intensity of the disturbance state f (kN2/s), §6.2.
pub const R1_f: u32 = 341;
/// Boolean: the LQG feeds back aL besides xp and pLe.
pub const lqg_aL: u32 = 342;
// Deformation compensation (§6).
/// Boolean: add the deformation estimate to the piston reference.
pub const deformation_compensation: u32 = 350;
/// Low-pass corner of the deformation estimate (rad/s).
pub const w_deformation: u32 = 351;
/// High-pass corner of the G_xp identifier (rad/s).
pub const w_hd: u32 = 352;
/// Low-pass corner of the G_xp identifier (rad/s).
pub const w_ld: u32 = 353;
// Impact detection (§7).
/// Boolean: impact detection on.
pub const impact_detection: u32 = 360;
/// High-pass corner on aL (rad/s).
pub const w_impact: u32 = 361;
/// Threshold on the high-passed aL (m/s2).
pub const impact_threshold: u32 = 362;
/// Low-pass corner of the contact-force estimate (rad/s).
pub const w_force: u32 = 363;
/// Corner of the static-force tracker (rad/s).
pub const w_static: u32 = 364;
/// Threshold on the contact-force estimate (N); 0 = criterion off.
pub const impact_force_threshold: u32 = 365;
// Inputs
/// Boolean: clears the impact latch.
pub const impact_reset: u32 = 370;
// Outputs
/// Boolean: an impact was detected (latched until impact_reset).
pub const impact: u32 = 380;
/// Estimated contact force (N), from (1)+(2).
pub const f_impact_hat: u32 = 381;
/// Estimated deformation xp - xL (m), (98) or f_hat/K (§6.2).
pub const deformation_hat: u32 = 382;
/// Estimated Kpx = K/A1 (Pa/m), (114).
pub const Kpx_hat: u32 = 383;
/// Estimated static force on the load (N).
pub const f_hat: u32 = 384;
/// High-passed load acceleration (m/s2).
pub const aL_hp: u32 = 385;
/// LQ gain L (36), SI units, on (xp, vp, xL, vL, p1, p2, xv, vv, x9).
pub const Lbar_1: u32 = 390;
pub const Lbar_2: u32 = 391;
pub const Lbar_3: u32 = 392;
pub const Lbar_4: u32 = 393;
pub const Lbar_5: u32 = 394;
pub const Lbar_6: u32 = 395;
pub const Lbar_7: u32 = 396;
pub const Lbar_8: u32 = 397;
pub const Lbar_9: u32 = 398;
/// Reference gain l0 of (34) (1/m).
pub const l0: u32 = 399;
/// Kalman gain K (39), SI units: `Kbar_<state>_<measurement>`.
pub const Kbar_1_xp: u32 = 400;
pub const Kbar_1_pLe: u32 = 401;
pub const Kbar_1_aL: u32 = 402;
pub const Kbar_2_xp: u32 = 403;
pub const Kbar_2_pLe: u32 = 404;
pub const Kbar_2_aL: u32 = 405;
pub const Kbar_3_xp: u32 = 406;
pub const Kbar_3_pLe: u32 = 407;
pub const Kbar_3_aL: u32 = 408;
pub const Kbar_4_xp: u32 = 409;
pub const Kbar_4_pLe: u32 = 410;
pub const Kbar_4_aL: u32 = 411;
pub const Kbar_5_xp: u32 = 412;
pub const Kbar_5_pLe: u32 = 413;
pub const Kbar_5_aL: u32 = 414;
pub const Kbar_6_xp: u32 = 415;
pub const Kbar_6_pLe: u32 = 416;
pub const Kbar_6_aL: u32 = 417;
pub const Kbar_7_xp: u32 = 418;
pub const Kbar_7_pLe: u32 = 419;
pub const Kbar_7_aL: u32 = 420;
pub const Kbar_8_xp: u32 = 421;
pub const Kbar_8_pLe: u32 = 422;
pub const Kbar_8_aL: u32 = 423;
pub const Kbar_9_xp: u32 = 424;
pub const Kbar_9_pLe: u32 = 425;
pub const Kbar_9_aL: u32 = 426;
/// Kalman gain rows of the disturbance state f (§6.2), N per unit of the measurement.
pub const Kbar_f_xp: u32 = 427;
pub const Kbar_f_pLe: u32 = 428;
pub const Kbar_f_aL: u32 = 429;

// 500-549: the identification's estimator (docs/model.md §4.3).
/// Enumeration: the pressure identifier's estimator, 1 report (RLS), 2 iv.
pub const identification: u32 = 500;
/// `identification` as a number (Integer alias for libcosim): 0 = as the
/// enumeration says, 1 report, 2 iv.
pub const identification_code: u32 = 501;
// 550-599: impact detection's force criterion (docs/model.md §9).
/// Relative uncertainty of M2, M1, Bp in the contact-force estimate (1).
pub const impact_uncertainty: u32 = 550;
/// Sensor noise on xp the force criterion's floor is derived from (m).
pub const impact_sigma_xp: u32 = 551;
/// Sensor noise on pLe the force criterion's floor is derived from (Pa).
pub const impact_sigma_pLe: u32 = 552;
/// Sensor noise on aL the force criterion's floor is derived from (m/s2).
pub const impact_sigma_aL: u32 = 553;
/// Output: the force criterion's present threshold (N).
pub const f_impact_threshold: u32 = 560;
/// Output: the detectability floor F_min (N).
pub const f_impact_min: u32 = 561;
/// Output, Integer: what set the latch: 0 none, 1 the high-passed aL, 2 the force estimate.
pub const impact_cause: u32 = 562;
