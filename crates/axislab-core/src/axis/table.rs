//! A piecewise-linear table `y(x)`, held constant beyond its ends.

use crate::error::{invalid, Result};

/// Breakpoints `(x, y)` with strictly increasing `x`; evaluated by linear interpolation.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    x: Vec<f64>,
    y: Vec<f64>,
}

impl Table {
    /// Build a table; `name` labels errors. `x` must be strictly increasing and everything finite.
    pub fn new(name: &str, x: Vec<f64>, y: Vec<f64>) -> Result<Self> {
        if x.len() != y.len() || x.is_empty() {
            return Err(invalid(
                name,
                format!("{} x and {} y values", x.len(), y.len()),
                "at least one (x, y) pair, as many x as y",
            ));
        }
        for (i, (&xi, &yi)) in x.iter().zip(&y).enumerate() {
            if !xi.is_finite() || !yi.is_finite() {
                return Err(invalid(format!("{name} point {i}"), format!("({xi}, {yi})"), "finite numbers"));
            }
            if i > 0 && xi <= x[i - 1] {
                return Err(invalid(format!("{name} point {i}"), xi, format!("x greater than {}", x[i - 1])));
            }
        }
        Ok(Self { x, y })
    }

    /// `y(x)`, linear between breakpoints and constant outside them; `y` of the first breakpoint for
    /// NaN (so that a diverging caller gets a number, not a panic, and detects its own divergence).
    #[inline]
    pub fn eval(&self, x: f64) -> f64 {
        let n = self.x.len();
        if !(x > self.x[0]) {
            return self.y[0];
        }
        if x >= self.x[n - 1] {
            return self.y[n - 1];
        }
        // partition_point: first breakpoint strictly greater than x; x lies in [k-1, k).
        let k = self.x.partition_point(|&xi| xi <= x);
        let (x0, x1, y0, y1) = (self.x[k - 1], self.x[k], self.y[k - 1], self.y[k]);
        y0 + (y1 - y0) * (x - x0) / (x1 - x0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_and_holds_ends() {
        let t = Table::new("t", vec![0.0, 1.0, 3.0], vec![0.0, 2.0, -2.0]).unwrap();
        assert_eq!(t.eval(-1.0), 0.0);
        assert_eq!(t.eval(0.5), 1.0);
        assert_eq!(t.eval(2.0), 0.0);
        assert_eq!(t.eval(9.0), -2.0);
    }

    proptest::proptest! {
        #[test]
        fn eval_is_finite_for_any_argument(x in proptest::num::f64::ANY) {
            let t = Table::new("t", vec![0.0, 1.0, 3.0], vec![0.0, 2.0, -2.0]).unwrap();
            let y = t.eval(x);
            proptest::prop_assert!(y.is_finite() && (-2.0..=2.0).contains(&y));
        }
    }

    #[test]
    fn rejects_unsorted() {
        assert!(Table::new("t", vec![0.0, 0.0], vec![1.0, 1.0]).is_err());
        assert!(Table::new("t", vec![], vec![]).is_err());
    }
}
