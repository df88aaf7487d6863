//! State-line strategies: when does an axis pull the shared state line low? (Seethaler (1993),
//! sections 3.4.2 and 4.1.2, `errflag.m`).
//!
//! Each slave compares its following error `e = R - θ` (reference minus measured position) with an
//! allowed error built from the expected velocity `v` at the current reference sample. While any slave
//! holds the line low, no slave advances its reference; every slave keeps closing its loop.

/// The error criterion that decides when an axis holds the state line low.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Criterion {
    /// The simple servo: the line is never pulled low.
    None,
    /// Static allowed error (Seethaler 1993, eq 4.1): hold while `sign(v)·e > δ_static`.
    Static,
    /// Absolute allowed error (Seethaler 1993, eq 3.12): hold while `|e| > |φ v| + δ_static`.
    Absolute,
    /// Sign-sensitive velocity-spline criterion (Seethaler 1993, eq 3.15): hold while `sign(v)·e > sign(v)·φ v + δ_static`.
    VelocitySpline,
}

/// The per-axis constants of a criterion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Allowance {
    /// Phase lag `φ` [s] in the allowed error: the theoretical ramp lag (Seethaler 1993, eq 3.8) times the allowance
    /// factor (the thesis's program recommends 1.25).
    pub phase_lag: f64,
    /// `δ_static` [BLU]: room for friction and quantisation.
    pub delta_static: f64,
}

impl Criterion {
    /// Whether an axis with following error `e` [BLU], expected velocity `v` [BLU/s] and direction
    /// `sign_v` (the sign of the last non-zero expected velocity, 0 before any motion) holds the line.
    #[inline(always)]
    pub fn holds(self, e: f64, v: f64, sign_v: f64, c: &Allowance) -> bool {
        match self {
            Criterion::None => false,
            Criterion::Static => sign_v * e > c.delta_static,
            Criterion::Absolute => e.abs() > (c.phase_lag * v).abs() + c.delta_static,
            Criterion::VelocitySpline => sign_v * e > sign_v * c.phase_lag * v + c.delta_static,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const C: Allowance = Allowance { phase_lag: 0.003, delta_static: 5.0 };

    #[test]
    fn velocity_spline_allows_the_ramp_lag_only_behind() {
        let v = 10_000.0; // BLU/s: expected lag 30 BLU
        assert!(!Criterion::VelocitySpline.holds(34.0, v, 1.0, &C));
        assert!(Criterion::VelocitySpline.holds(36.0, v, 1.0, &C));
        // Leading the reference never holds the sign-sensitive line...
        assert!(!Criterion::VelocitySpline.holds(-500.0, v, 1.0, &C));
        // ...but holds the absolute one (eq 3.12).
        assert!(Criterion::Absolute.holds(-500.0, v, 1.0, &C));
        // Reversed motion mirrors the test.
        assert!(Criterion::VelocitySpline.holds(-36.0, -v, -1.0, &C));
        assert!(!Criterion::VelocitySpline.holds(-34.0, -v, -1.0, &C));
    }

    #[test]
    fn static_and_none() {
        assert!(Criterion::Static.holds(6.0, 1e4, 1.0, &C));
        assert!(!Criterion::Static.holds(4.0, 1e4, 1.0, &C));
        assert!(!Criterion::None.holds(1e9, 0.0, 1.0, &C));
    }
}
