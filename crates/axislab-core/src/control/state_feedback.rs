//! Full state feedback realised by backward differences (Pasch 1984, appendix ii).
//!
//! The feedback path `1 + Kv s + Ka s²` (eq ii1) under the backward rectangular rule
//! `s = (1 - z⁻¹)/τ` (eq ii2 with its sign corrected) becomes eq ii3:
//! `f[n] = ((τ² + Kv τ + Ka) X[n] - (Kv τ + 2 Ka) X[n-1] + Ka X[n-2]) / τ²`,
//! and the loop's command is `u = K (r - f)` (Fig 26, eq 48).

use crate::error::{finite, positive, Result};

/// The difference-equation state feedback of Pasch (1984) eq ii3 with forward gain `K`.
#[derive(Debug, Clone)]
pub struct DifferenceFeedback {
    gain: f64,
    c0: f64,
    c1: f64,
    c2: f64,
    x1: f64,
    x2: f64,
}

impl DifferenceFeedback {
    /// Coefficients from `Kv`, `Ka` (Pasch 1984, eqs 51-52) and the sample period `tau`.
    pub fn new(gain: f64, kv: f64, ka: f64, tau: f64) -> Result<Self> {
        finite("K", gain)?;
        finite("Kv", kv)?;
        finite("Ka", ka)?;
        positive("sample period", tau)?;
        let t2 = tau * tau;
        Ok(Self {
            gain,
            c0: (t2 + kv * tau + ka) / t2,
            c1: -(kv * tau + 2.0 * ka) / t2,
            c2: ka / t2,
            x1: 0.0,
            x2: 0.0,
        })
    }

    /// The command for reference `r` and measured position `x` (Pasch 1984 eq ii3, then `K (r - f)`).
    #[inline]
    pub fn update(&mut self, r: f64, x: f64) -> f64 {
        let f = self.c0 * x + self.c1 * self.x1 + self.c2 * self.x2;
        self.x2 = self.x1;
        self.x1 = x;
        self.gain * (r - f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn second_difference_of_a_parabola_is_exact() {
        // With K = 1, r = 0, Kv = 0, Ka = 1: -u = x + second difference; x = t² gives x + 2 once
        // two past samples exist.
        let tau = 0.01;
        let mut f = DifferenceFeedback::new(1.0, 0.0, 1.0, tau).unwrap();
        let mut last = 0.0;
        for k in 0..5 {
            let t = k as f64 * tau;
            last = -f.update(0.0, t * t) - t * t;
        }
        assert!((last - 2.0).abs() < 1e-9);
    }
}
