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
/// Valve natural frequency of the identifiers' valve model (rad/s), (10); 0 = off.
pub const wv_id: u32 = 200;
/// Valve damping of the identifiers' valve model (1), (10).
pub const zv_id: u32 = 201;
