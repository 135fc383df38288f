//! The seeded mutation test of FMU-state blobs, for the model crates'
//! regular suites, under both APIs: blobs a model wrote are changed (a
//! variable's value, the time, a number after any section tag, bytes cut
//! or inserted), sealed again with the checksum recomputed so the values
//! are reached, and restored through FMI 2.0 or FMI 3.0 in turn. A refused
//! blob must leave the instance as it was; an accepted one must be a state
//! that calls could have produced: every input and parameter one a set
//! accepts, every output finite and within its range, and 200 steps must
//! succeed with such outputs. A failure names the case's seed to replay it.

use std::ptr;

use fmi2::ffi::{fmi2GetBoolean, fmi2GetInteger, fmi2GetReal};
use fmi2::harness::Fmu;
use fmi3::ffi::{fmi3GetBoolean, fmi3GetFloat64, fmi3GetInt32, fmi3GetInt64};
use fmi3::harness::{Fmu3, OK};
use fmu_core::Model;
use modeldesc::{Causality, Kind, ModelDescription, Variable};

use crate::forge::{Rng, all_tags, mutate, put_f64, reseal};

/// The steps an accepted state must run, of `STEP` s each.
pub const STEPS: usize = 200;
const STEP: f64 = 1e-3;

/// Where `Instance::payload` keeps the time and the values: after the mode
/// (8 bytes) the time, the start time, the tolerance and the stop time
/// (each an f64 after a flag for the last two), then the values' count.
const TIME_AT: usize = 8;
const VALUES_AT: usize = 8 + 8 + 8 + 9 + 9;

/// What a run of the fuzz test did.
#[derive(Debug, Default)]
pub struct Tally {
    pub cases: usize,
    pub accepted: usize,
}

/// Values a forger gives a variable of `kind`.
fn forged_value(rng: &mut Rng, v: &Variable, old: f64) -> f64 {
    let edges: &[f64] = match &v.kind {
        Kind::Real { .. } => &[1e300, -1e300, 1e15, -1e9, 0.0, -1.0, 1e-300],
        Kind::Integer => &[2147483648.0, -2147483649.0, 1e300, 0.5, -1.0, 0.0],
        Kind::Boolean => &[2.0, 0.5, -1.0, 0.0, 1.0],
        Kind::Enumeration { items, .. } => &[0.0, items.len() as f64 + 1.0, 1.0, 2.0, 1e300],
    };
    match rng.below(3) {
        0 => old * [-1.0, 2.0, 1e6, 1.0 + 1e-6][rng.below(4)],
        _ => edges[rng.below(edges.len())],
    }
}

/// One forged payload from `payload`: one to three mutations, described.
fn forge(rng: &mut Rng, md: &ModelDescription, payload: &mut Vec<u8>) -> Vec<String> {
    let mut done = Vec::new();
    let n_values = u64::from_le_bytes(payload[VALUES_AT..VALUES_AT + 8].try_into().unwrap());
    let model_at = VALUES_AT + 8 + 8 * n_values as usize + 1 + 8;
    for _ in 0..1 + rng.below(3) {
        match rng.below(10) {
            0..=2 => {
                let v = &md.variables[rng.below(md.variables.len())];
                let at = VALUES_AT + 8 + 8 * v.value_reference as usize;
                let old = f64::from_le_bytes(payload[at..at + 8].try_into().unwrap());
                let x = forged_value(rng, v, old);
                put_f64(payload, at, x);
                done.push(format!("{} = {x:e}", v.name));
            }
            3 => {
                let old = f64::from_le_bytes(payload[TIME_AT..TIME_AT + 8].try_into().unwrap());
                // Times a master's steps can reach from the start, and before it
                // (a time far beyond gives steps below its resolution, which
                // the step refuses as the master's error, not the state's).
                let x = [
                    old + 0.5,
                    old - 0.5,
                    old + 1e3,
                    -1e9,
                    old - 1e-9,
                    old + 1e-9,
                ][rng.below(6)];
                put_f64(payload, TIME_AT, x);
                done.push(format!("time = {x:e}"));
            }
            _ if payload.len() > model_at => {
                let mut model = payload.split_off(model_at);
                let tags = all_tags(&model);
                let before = model.clone();
                mutate(rng, &mut model, &tags);
                done.push(describe(&before, &model));
                payload.extend_from_slice(&model);
            }
            _ => {}
        }
    }
    done
}

/// Where `after` differs from `before`: the section tag before it and the number there.
fn describe(before: &[u8], after: &[u8]) -> String {
    let at = (before.iter().zip(after))
        .position(|(a, b)| a != b)
        .unwrap_or(before.len().min(after.len()));
    let tag = (all_tags(before).into_iter())
        .rfind(|&t| t <= at)
        .and_then(|t| tag_name(before, t))
        .unwrap_or_default();
    let word = |b: &[u8]| {
        (at + 8 <= b.len()).then(|| f64::from_le_bytes(b[at..at + 8].try_into().unwrap()))
    };
    format!(
        "byte {at} after section {tag:?}: {:?} -> {:?} (length {} -> {})",
        word(before),
        word(after),
        before.len(),
        after.len()
    )
}

/// The name of the tag that ends at `end`.
fn tag_name(bytes: &[u8], end: usize) -> Option<String> {
    (1..=40.min(end.saturating_sub(8))).find_map(|len| {
        let at = end - len - 8;
        let n = u64::from_le_bytes(bytes[at..at + 8].try_into().ok()?);
        (n == len as u64).then(|| String::from_utf8_lossy(&bytes[end - len..end]).into_owned())
    })
}

/// The value of every variable, read through FMI 2.0 in one call per type.
fn values2<'a>(fmu: &Fmu, md: &'a ModelDescription) -> Result<Vec<(&'a Variable, f64)>, String> {
    let of = |real: bool, boolean: bool| -> Vec<&'a Variable> {
        (md.variables.iter())
            .filter(|v| matches!(v.kind, Kind::Real { .. }) == real)
            .filter(|v| (v.kind == Kind::Boolean) == boolean)
            .collect()
    };
    let (reals, booleans, integers) = (of(true, false), of(false, true), of(false, false));
    let vrs = |vs: &[&Variable]| vs.iter().map(|v| v.value_reference).collect::<Vec<_>>();
    let (r, b, i) = (vrs(&reals), vrs(&booleans), vrs(&integers));
    let (mut x, mut y, mut z) = (vec![0.0; r.len()], vec![0; b.len()], vec![0; i.len()]);
    let status = fmu.with(|c| {
        // SAFETY: `c` is live and every array has its true length.
        unsafe {
            [
                fmi2GetReal(c, r.as_ptr(), r.len(), x.as_mut_ptr()),
                fmi2GetBoolean(c, b.as_ptr(), b.len(), y.as_mut_ptr()),
                fmi2GetInteger(c, i.as_ptr(), i.len(), z.as_mut_ptr()),
            ]
        }
    });
    if status != [0; 3] {
        return Err(format!("fmi2Get of every variable gave {status:?}"));
    }
    let y = y.into_iter().map(|b| b as f64);
    let z = z.into_iter().map(|n| n as f64);
    Ok((reals.into_iter().zip(x))
        .chain(booleans.into_iter().zip(y))
        .chain(integers.into_iter().zip(z))
        .collect())
}

/// The scalar variables through FMI 3.0 (arrays are read whole in FMI 3.0;
/// FMI 2.0 reads their elements), one call per type.
fn values3<'a>(fmu: &Fmu3, md: &'a ModelDescription) -> Result<Vec<(&'a Variable, f64)>, String> {
    let scalars = || md.variables.iter().filter(|v| v.array.is_none());
    let of =
        |f: fn(&Kind) -> bool| -> Vec<&'a Variable> { scalars().filter(|v| f(&v.kind)).collect() };
    let reals = of(|k| matches!(k, Kind::Real { .. }));
    let booleans = of(|k| *k == Kind::Boolean);
    let integers = of(|k| *k == Kind::Integer);
    let enumerations = of(|k| matches!(k, Kind::Enumeration { .. }));
    let vrs = |vs: &[&Variable]| vs.iter().map(|v| v.value_reference).collect::<Vec<_>>();
    let (r, b, i, e) = (
        vrs(&reals),
        vrs(&booleans),
        vrs(&integers),
        vrs(&enumerations),
    );
    let mut x = vec![0.0; r.len()];
    let mut y = vec![false; b.len()];
    let mut z = vec![0; i.len()];
    let mut w = vec![0; e.len()];
    let status = fmu.with(|c| {
        // SAFETY: `c` is live and every array has its true length.
        unsafe {
            [
                fmi3GetFloat64(c, r.as_ptr(), r.len(), x.as_mut_ptr(), x.len()),
                fmi3GetBoolean(c, b.as_ptr(), b.len(), y.as_mut_ptr(), y.len()),
                fmi3GetInt32(c, i.as_ptr(), i.len(), z.as_mut_ptr(), z.len()),
                fmi3GetInt64(c, e.as_ptr(), e.len(), w.as_mut_ptr(), w.len()),
            ]
        }
    });
    if status != [OK; 4] {
        return Err(format!("fmi3Get of every scalar gave {status:?}"));
    }
    let y = y.into_iter().map(|b| b as u8 as f64);
    let z = z.into_iter().map(f64::from);
    let w = w.into_iter().map(|n| n as f64);
    Ok((reals.into_iter().zip(x))
        .chain(booleans.into_iter().zip(y))
        .chain(integers.into_iter().zip(z))
        .chain(enumerations.into_iter().zip(w))
        .collect())
}

/// Every input and parameter one a set accepts, every output finite and within its range.
fn check_values(values: &[(&Variable, f64)]) -> Result<(), String> {
    for &(v, x) in values {
        match v.causality {
            Causality::Input | Causality::Parameter | Causality::Output => v.check(x)?,
            _ => {}
        }
    }
    Ok(())
}

/// An instance of either API.
enum Either {
    Two(Fmu),
    Three(Fmu3),
}

impl Either {
    /// Deserialize and set `bytes`: whether both succeeded (a deserialized
    /// state must also set).
    fn restore(&self, bytes: &[u8]) -> Result<bool, String> {
        let mut slot = ptr::null_mut();
        let (de, set) = match self {
            Either::Two(f) => match f.deserialize(bytes, &mut slot) {
                0 => {
                    let s = f.set_state(slot);
                    assert_eq!(f.free_state(&mut slot), 0);
                    (0, s)
                }
                s => (s, s),
            },
            Either::Three(f) => match f.deserialize(bytes, &mut slot) {
                OK => {
                    let s = f.set_state(slot);
                    assert_eq!(f.free_state(&mut slot), OK);
                    (OK, s)
                }
                s => (s, s),
            },
        };
        match (de, set) {
            (0, 0) => Ok(true),
            (0, s) => Err(format!("deserialized, but SetFMUState gave {s}")),
            _ => Ok(false),
        }
    }

    fn time(&self) -> f64 {
        match self {
            Either::Two(f) => f.last_time().expect("a running instance has a time"),
            Either::Three(f) => f.get1(modeldesc::xml3::TIME_VALUE_REFERENCE),
        }
    }

    fn step(&self, t: f64) -> i32 {
        match self {
            Either::Two(f) => f.step(t, STEP),
            Either::Three(f) => f.step(t, STEP).0,
        }
    }

    fn values<'a>(&self, md: &'a ModelDescription) -> Result<Vec<(&'a Variable, f64)>, String> {
        match self {
            Either::Two(f) => values2(f, md),
            Either::Three(f) => values3(f, md),
        }
    }

    /// The checks of an accepted state, its 200 steps, the checks after.
    fn run(&self, md: &ModelDescription) -> Result<(), String> {
        check_values(&self.values(md)?).map_err(|e| format!("restored: {e}"))?;
        let mut t = self.time();
        for k in 0..STEPS {
            let s = self.step(t);
            if s != 0 {
                return Err(format!("step {k} from t = {t} gave status {s}"));
            }
            t += STEP;
        }
        check_values(&self.values(md)?).map_err(|e| format!("after {STEPS} steps: {e}"))
    }
}

/// `cases` forged blobs from `bases` (blobs of model `M`, all in step
/// mode), restored in turn through FMI 2.0 and FMI 3.0; panics on the first
/// case that breaks a rule, naming its seed.
pub fn fuzz<M: Model>(bases: &[Vec<u8>], cases: usize, seed: u64) -> Tally {
    let md = M::description();
    let guid = md.guid();
    let apis = [
        Either::Two(Fmu::running::<M>()),
        Either::Three(Fmu3::running::<M>()),
    ];
    let mut tally = Tally::default();
    for case in 0..cases {
        let case_seed = seed ^ (case as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        let mut rng = Rng(case_seed);
        let base = &bases[rng.below(bases.len())];
        let mut done = Vec::new();
        let forged = reseal(&guid, base, |p| done = forge(&mut rng, &md, p));
        let api = &apis[case % 2];
        let what = format!(
            "case {case} (seed {case_seed:#x}, FMI {}, {})",
            2 + case % 2,
            done.join("; ")
        );
        tally.cases += 1;
        let before = api
            .values(&md)
            .map(|v| v.iter().map(|(_, x)| x.to_bits()).collect::<Vec<_>>());
        match api.restore(&forged) {
            Ok(true) => {
                tally.accepted += 1;
                if let Err(e) = api.run(&md) {
                    panic!("{what}: an accepted state is not one calls could produce: {e}");
                }
            }
            Ok(false) => {
                let after = api
                    .values(&md)
                    .map(|v| v.iter().map(|(_, x)| x.to_bits()).collect::<Vec<_>>());
                assert_eq!(
                    before, after,
                    "{what}: a refused state changed the instance"
                );
            }
            Err(e) => panic!("{what}: {e}"),
        }
    }
    tally
}
