//! The states a plant can reach, as an interval per state, and the check of
//! a restored state against it: a state outside cannot come from any
//! sequence of calls and is refused, naming the state and its interval.

use modeldesc::Num;

/// The interval of each state (unbounded: ±∞).
pub type Reach<const N: usize> = [(f64, f64); N];

/// The largest speed a mass `m` reaches when a force of at most `force`
/// works on it over at most `travel`: all the work as kinetic energy,
/// √(2 force travel / m).
pub fn speed(force: f64, travel: f64, m: f64) -> f64 {
    (2.0 * force * travel / m).sqrt()
}

/// Whether `x` lies in `reach`; the error names section `section`'s state.
pub fn check<const N: usize>(
    section: &str,
    names: &[&str; N],
    x: &[f64; N],
    reach: &Reach<N>,
) -> Result<(), String> {
    for i in 0..N {
        let (lo, hi) = reach[i];
        if !(lo..=hi).contains(&x[i]) {
            return Err(format!(
                "FMU state section {section}: {} = {} is beyond the reachable [{}, {}]",
                names[i],
                Num(x[i]),
                Num(lo),
                Num(hi)
            ));
        }
    }
    Ok(())
}
