//! A discrete-time linear block `x[k+1] = A x[k] + B u[k]`, `y[k] = C x[k] + D u[k]`.
//!
//! Continuous plants are discretised exactly (zero-order hold, Oei (1996) eqs 3.7-3.8) by
//! the Python side, which owns the matrix exponential; the core only steps the result, so that every
//! linear plant of the design chapters (the DC servo 2.1-2.2, the compliant arm 2.3-2.16, the velocity
//! servo of Pasch (1984) ch. 4) runs through one tight loop.

use crate::error::{all_finite, all_finite_rows, finite, invalid, Result};

/// A single-input single-output discrete state-space block with its state.
#[derive(Debug, Clone)]
pub struct DiscreteLti {
    n: usize,
    a: Vec<f64>,
    b: Vec<f64>,
    c: Vec<f64>,
    d: f64,
    x: Vec<f64>,
    scratch: Vec<f64>,
}

impl DiscreteLti {
    /// Build from row-major `a` (n×n), `b` (n), `c` (n) and `d`; the state starts at zero.
    ///
    /// Every entry must be finite (the error names `a[i, j]`, `b[i]`, `c[i]` or `d`) and the order at
    /// most [`crate::budget::MAX_ORDER`].
    pub fn new(a: &[f64], b: &[f64], c: &[f64], d: f64) -> Result<Self> {
        let n = b.len();
        if a.len() != n * n || c.len() != n {
            return Err(invalid(
                "plant matrices",
                format!("A {} entries, B {}, C {}", a.len(), n, c.len()),
                "A with n*n entries for n = len(B) = len(C)",
            ));
        }
        crate::budget::check_order("plant order", n)?;
        all_finite_rows("a", a, n)?;
        all_finite("b", b)?;
        all_finite("c", c)?;
        finite("d", d)?;
        Ok(Self { n, a: a.to_vec(), b: b.to_vec(), c: c.to_vec(), d, x: vec![0.0; n], scratch: vec![0.0; n] })
    }

    /// The state order.
    pub fn order(&self) -> usize {
        self.n
    }

    /// Set the state to zero.
    pub fn reset(&mut self) {
        self.x.iter_mut().for_each(|v| *v = 0.0);
    }

    /// The output `C x + D u` for the present state.
    #[inline]
    pub fn output(&self, u: f64) -> f64 {
        self.c.iter().zip(&self.x).map(|(c, x)| c * x).sum::<f64>() + self.d * u
    }

    /// Advance one sample under input `u`, returning the output *before* the update (`y[k]`).
    #[inline]
    pub fn step(&mut self, u: f64) -> f64 {
        let y = self.output(u);
        let n = self.n;
        for i in 0..n {
            let row = &self.a[i * n..(i + 1) * n];
            self.scratch[i] = row.iter().zip(&self.x).map(|(a, x)| a * x).sum::<f64>() + self.b[i] * u;
        }
        std::mem::swap(&mut self.x, &mut self.scratch);
        y
    }

    /// The largest absolute state, used to detect divergence.
    #[inline]
    pub fn state_norm_inf(&self) -> f64 {
        self.x.iter().fold(0.0_f64, |m, v| if v.abs() > m || v.is_nan() { v.abs() } else { m })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_order_step_matches_closed_form() {
        // x[k+1] = a x[k] + (1-a) u: the unit step gives 1 - a^k.
        let a = 0.9;
        let mut s = DiscreteLti::new(&[a], &[1.0 - a], &[1.0], 0.0).unwrap();
        for k in 0..50 {
            let y = s.step(1.0);
            assert!((y - (1.0 - a.powi(k))).abs() < 1e-12);
        }
    }

    #[test]
    fn mismatched_sizes_are_refused() {
        assert!(DiscreteLti::new(&[1.0, 0.0], &[1.0], &[1.0], 0.0).is_err());
        assert!(DiscreteLti::new(&[f64::NAN], &[1.0], &[1.0], 0.0).is_err());
    }
}
