//! The valve command as the control laws hand it on: the limit |u| ≤ u_max
//! (the identifiers see the limited command), the dead-band compensation
//! added last, and the opening beyond the dead band that a compensated
//! command gives (the linear model's xV, (12)–(21)).

/// The command of one step (the default: 0, not limited).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Command {
    /// The command before the limit.
    pub unlimited: f64,
    /// The limited command, |u| ≤ u_max: what the identifiers see.
    pub limited: f64,
    pub is_limited: bool,
}

impl Command {
    /// `unlimited` limited to |u| ≤ u_max.
    pub fn limit(unlimited: f64, u_max: f64) -> Command {
        let limited = unlimited.clamp(-u_max, u_max);
        Command {
            unlimited,
            limited,
            is_limited: limited != unlimited,
        }
    }
}

impl Command {
    /// A restored command with its output `u`: one that `limit` gives for
    /// some limit within the valve's range (u_max is tunable, so a state
    /// saved between a retune and the next step holds the old limit's
    /// command), and `u` its dead-band compensation for some u_db ≥ 0
    /// (also tunable): of the command's sign, |limited| ≤ |u| ≤ 1.
    pub fn check_restored(&self, u: f64) -> Result<(), String> {
        let l = self.limited;
        let limited = (Command::limit(self.unlimited, l.abs()) == *self
            || Command::limit(self.unlimited, 1.0) == *self)
            && l.abs() <= 1.0;
        if !limited {
            return Err(format!(
                "FMU state section command: {self:?} is not a command limited to |u| <= u_max <= 1"
            ));
        }
        let compensated = u.abs() <= 1.0
            && u.abs() >= l.abs()
            && (l == 0.0 && u == 0.0 || u.signum() == l.signum() && l != 0.0);
        if !compensated {
            return Err(format!(
                "FMU state section command: u = {u} is not the dead-band compensation of the \
                 limited command {l} (|u| within [|{l}|, 1], of its sign)"
            ));
        }
        Ok(())
    }
}

/// The limit of the command with dead band compensation: the smoothing
/// width of the compensation's sign function (command units).
pub const DEADBAND_WIDTH: f64 = 0.01;

/// Dead-band compensation: adds ±u_db to the command, with a linear ramp
/// over |u| < DEADBAND_WIDTH so the command stays continuous at zero;
/// the result is limited to the valve's range |u| ≤ 1.
pub fn deadband_compensation(u: f64, u_db: f64) -> f64 {
    (u + u_db * (u / DEADBAND_WIDTH).clamp(-1.0, 1.0)).clamp(-1.0, 1.0)
}

/// The valve opening beyond the dead band u_db that a compensated command
/// (or spool position) u gives: sign(u) max(|u| − u_db, 0). For the
/// compensation of a limited command |u_l| ≥ DEADBAND_WIDTH it is u_l;
/// inside the dead band it is 0. The linear model's xV (12)–(21).
pub fn effective_opening(u: f64, u_db: f64) -> f64 {
    u.signum() * (u.abs() - u_db).max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deadband_compensation_is_continuous_and_limited() {
        assert_eq!(deadband_compensation(0.0, 0.05), 0.0);
        assert!((deadband_compensation(0.2, 0.05) - 0.25).abs() < 1e-15);
        assert!((deadband_compensation(-0.2, 0.05) + 0.25).abs() < 1e-15);
        assert!((deadband_compensation(0.005, 0.05) - 0.03).abs() < 1e-15);
        assert_eq!(deadband_compensation(0.99, 0.05), 1.0);
    }
}
