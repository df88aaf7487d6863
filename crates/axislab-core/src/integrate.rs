//! Fixed-step integration of the continuous part of a loop between two controller samples.
//!
//! The thesis's simulation program (Seethaler 1993, appendix 3, `runge2.m`) integrates the
//! velocity loop with a second-order Runge-Kutta (Heun) rule in three substeps per slave period; RK4 is
//! offered for a check of the integration error.

/// The integration rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Heun's rule, `y += (k1 + k2)/2` with `k2 = h f(y + k1)`, as `runge2.m` does.
    Rk2,
    /// The classical fourth-order Runge-Kutta rule.
    Rk4,
}

#[inline(always)]
fn axpy<const N: usize>(y: &[f64; N], h: f64, k: &[f64; N]) -> [f64; N] {
    let mut out = *y;
    for i in 0..N {
        out[i] += h * k[i];
    }
    out
}

/// Advance `y` by one step `h` of `dy/dt = f(t, y)` with the given rule.
///
/// The state is a fixed-size array so that a step does no heap allocation.
#[inline]
pub fn step<const N: usize, F>(method: Method, f: &F, t: f64, y: &mut [f64; N], h: f64)
where
    F: Fn(f64, &[f64; N]) -> [f64; N],
{
    match method {
        Method::Rk2 => {
            let k1 = f(t, y);
            let k2 = f(t + h, &axpy(y, h, &k1));
            for i in 0..N {
                y[i] += 0.5 * h * (k1[i] + k2[i]);
            }
        }
        Method::Rk4 => {
            let k1 = f(t, y);
            let k2 = f(t + 0.5 * h, &axpy(y, 0.5 * h, &k1));
            let k3 = f(t + 0.5 * h, &axpy(y, 0.5 * h, &k2));
            let k4 = f(t + h, &axpy(y, h, &k3));
            for i in 0..N {
                y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// dy/dt = -y from y(0) = 1: the global error of RK2 falls as h^2 and of RK4 as h^4.
    fn decay_error(method: Method, n: usize) -> f64 {
        let f = |_t: f64, y: &[f64; 1]| [-y[0]];
        let mut y = [1.0];
        let h = 1.0 / n as f64;
        for k in 0..n {
            step(method, &f, k as f64 * h, &mut y, h);
        }
        (y[0] - (-1.0f64).exp()).abs()
    }

    #[test]
    fn rk2_is_second_order() {
        let ratio = decay_error(Method::Rk2, 50) / decay_error(Method::Rk2, 100);
        assert!((ratio - 4.0).abs() < 0.1, "ratio {ratio}");
    }

    #[test]
    fn rk4_is_fourth_order() {
        let ratio = decay_error(Method::Rk4, 20) / decay_error(Method::Rk4, 40);
        assert!((ratio - 16.0).abs() < 0.5, "ratio {ratio}");
    }

    #[test]
    fn constant_acceleration_is_exact_for_both() {
        // dθ/dt = ω, dω/dt = 2: both rules integrate a quadratic exactly.
        let f = |_t: f64, y: &[f64; 2]| [y[1], 2.0];
        for m in [Method::Rk2, Method::Rk4] {
            let mut y = [0.0, 0.0];
            for k in 0..10 {
                step(m, &f, k as f64 * 0.1, &mut y, 0.1);
            }
            assert!((y[0] - 1.0).abs() < 1e-12 && (y[1] - 2.0).abs() < 1e-12);
        }
    }
}
