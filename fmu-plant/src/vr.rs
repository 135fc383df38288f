//! Value references of CranePlant, one constant per variable, named as the
//! variable is. The variable table (`variables.rs`) uses these through
//! `vr!`, and the C header shows them as `CranePlant_vr_<name>`.
#![allow(non_upper_case_globals)]

// Inputs
/// Valve command, normalized (1); |u| <= 1 is the valve's range.
pub const u: u32 = 0;
/// External force on the load (N); positive pushes the load toward -x, as in (2).
pub const f: u32 = 1;

// Outputs
/// Piston position (m), measurement y1 (16).
pub const xp: u32 = 10;
/// Effective load pressure p1 - (A2/A1) p2 (Pa), measurement y2 (17).
pub const pLe: u32 = 11;
/// Load acceleration (m/s2), measurement y3 (18).
pub const aL: u32 = 12;
/// Load position referred to the cylinder (m).
pub const xL: u32 = 13;
/// Piston velocity (m/s).
pub const vp: u32 = 14;
/// Load velocity (m/s).
pub const vL: u32 = 15;
/// Pressure in chamber 1 (Pa).
pub const p1: u32 = 16;
/// Pressure in chamber 2 (Pa).
pub const p2: u32 = 17;
/// Valve spool position, normalized (1).
pub const xv: u32 = 18;

// Parameters (docs/model.md §2)
/// Piston area, chamber 1 (m2).
pub const A1: u32 = 50;
/// Annulus area, chamber 2 (m2).
pub const A2: u32 = 51;
/// Chamber length and stroke (m).
pub const l: u32 = 52;
/// Bulk modulus of the oil (Pa).
pub const beta: u32 = 53;
/// Piston mass (kg).
pub const M1: u32 = 54;
/// Load mass referred to the cylinder (kg); tunable.
pub const M2: u32 = 55;
/// Structural stiffness referred to the cylinder (N/m).
pub const K: u32 = 56;
/// Structural damping (N.s/m).
pub const B: u32 = 57;
/// Piston friction (N.s/m).
pub const Bp: u32 = 58;
/// Valve flow gain (m3/s per unit u).
pub const Kq: u32 = 59;
/// Valve flow-pressure coefficient (m3/(s.Pa)).
pub const Kc: u32 = 60;
/// Valve bandwidth (rad/s).
pub const wv: u32 = 61;
/// Valve damping (1).
pub const zv: u32 = 62;
/// Initial piston position (m).
pub const xp0: u32 = 63;

// Outputs of the nonlinear variant (0 in the linear one)
/// Contact force of the obstacle on the load (N), >= 0.
pub const f_contact: u32 = 19;
/// End-stop force on the piston (N), +x positive.
pub const f_stop: u32 = 20;
/// Integer: internal integrator steps of the last doStep.
pub const n_steps: u32 = 21;

// Variant and the nonlinear variant's parameters (docs/model.md §3)
/// Enumeration: 1 = linear, 2 = nonlinear.
pub const model: u32 = 100;
/// Supply pressure (Pa, absolute).
pub const ps: u32 = 101;
/// Tank pressure (Pa, absolute).
pub const pt: u32 = 102;
/// Dead volume of chamber 1 (m3).
pub const V01: u32 = 103;
/// Dead volume of chamber 2 (m3).
pub const V02: u32 = 104;
/// Static load force on the load mass, gravity of boom and load (N).
pub const F0: u32 = 105;
/// Spool overlap (dead band), fraction of the spool's range (1).
pub const overlap: u32 = 106;
/// Regularization pressure of the orifice law near dp = 0 (Pa).
pub const dp_reg: u32 = 107;
/// Largest pump flow (m3/s).
pub const q_pump: u32 = 108;
/// End-stop stiffness (N/m).
pub const k_stop: u32 = 109;
/// End-stop damping (N.s/m).
pub const d_stop: u32 = 110;
/// Boolean: obstacle under the load present.
pub const obstacle: u32 = 111;
/// Load position at which the obstacle is touched (m).
pub const x_obstacle: u32 = 112;
/// Obstacle stiffness (N/m).
pub const k_obstacle: u32 = 113;
/// Obstacle damping (N.s/m).
pub const d_obstacle: u32 = 114;
/// Standard deviation of the noise on xp (m).
pub const sigma_xp: u32 = 115;
/// Standard deviation of the noise on pLe (Pa).
pub const sigma_pLe: u32 = 116;
/// Standard deviation of the noise on aL (m/s2).
pub const sigma_aL: u32 = 117;
/// Integer: seed of the sensor noise.
pub const seed: u32 = 118;
/// Integer: the variant for importers that ignore Enumeration variables
/// (libcosim): 0 = as `model` says, 1 = linear, 2 = nonlinear.
pub const model_code: u32 = 119;
/// Pressure below which the oil's effective bulk modulus falls (Pa).
pub const p_cav: u32 = 120;

// 170-199: load-holding valves (docs/model.md §3.2)
/// Boolean: a pilot-operated check valve between each service port and its chamber.
pub const load_holding: u32 = 170;
/// Spool opening beyond the overlap that fully pilots a check valve open (1).
pub const pilot_opening: u32 = 171;
