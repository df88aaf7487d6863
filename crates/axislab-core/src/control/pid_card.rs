//! The servo card's "proportional, accumulator, difference" filter (Oei 1996, eq 4.3).
//!
//! `y[n] = Kp e[n] + Ki Σ_{m=0}^{lim} e[n-m] / 256 + Kd (e[n] - e[n-1])`, in integer arithmetic: the
//! gains are integers in the card's range, the sum runs over a finite window of `lim + 1` samples
//! (so its z-transform (4.5) has a zero at z = 1 that cancels the accumulator's pole), and both the
//! window sum and the output saturate at 16 bits, as the card holds its largest value instead of
//! wrapping. Modelled here so that these effects act as on the card, not as a linear approximation.

use crate::error::{invalid, Result};

/// The largest gain the card accepts (Oei 1996 section 4.3: "any integer value between 0 and 25000"
/// for Kp and Kd; the card's registers are 16-bit signed, so 32767 is the hard limit).
pub const MAX_GAIN: i64 = 32767;
/// The 16-bit signed limits of the card's accumulator and output.
pub const WORD_MIN: i64 = -32768;
/// See [`WORD_MIN`].
pub const WORD_MAX: i64 = 32767;

/// State and gains of the card's PID filter.
#[derive(Debug, Clone)]
pub struct PidCard {
    kp: i64,
    ki: i64,
    kd: i64,
    window: Vec<i64>,
    head: usize,
    sum: i64,
    previous: i64,
}

impl PidCard {
    /// A filter with integer gains in `0..=MAX_GAIN` and summation limit `lim` (window `lim + 1`).
    pub fn new(kp: i64, ki: i64, kd: i64, lim: usize) -> Result<Self> {
        for (name, g) in [("Kp", kp), ("Ki", ki), ("Kd", kd)] {
            if !(0..=MAX_GAIN).contains(&g) {
                return Err(invalid(name, g, format!("an integer in 0..={MAX_GAIN}")));
            }
        }
        if lim > 32767 {
            return Err(invalid("lim", lim, "an integer in 0..=32767"));
        }
        Ok(Self { kp, ki, kd, window: vec![0; lim + 1], head: 0, sum: 0, previous: 0 })
    }

    /// One filter update for the error `e` (counts); returns the saturated 16-bit output.
    ///
    /// The window sum is kept exact and saturated only where it is read, so that leaving
    /// saturation is as on a card that stores the clamped register: the clamp applies to the value
    /// used in (4.3), matching "it holds the maximum value".
    #[inline]
    pub fn update(&mut self, e: i64) -> i64 {
        let e = e.clamp(WORD_MIN, WORD_MAX);
        self.sum += e - self.window[self.head];
        self.window[self.head] = e;
        self.head = if self.head + 1 == self.window.len() { 0 } else { self.head + 1 };
        let acc = self.sum.clamp(WORD_MIN, WORD_MAX);
        let y = self.kp * e + self.ki * acc / 256 + self.kd * (e - self.previous);
        self.previous = e;
        y.clamp(WORD_MIN, WORD_MAX)
    }

    /// Whether an unclamped output would have exceeded 16 bits on the last call is not kept; callers
    /// compare the returned value with [`WORD_MIN`]/[`WORD_MAX`].
    pub fn is_saturated(y: i64) -> bool {
        y <= WORD_MIN || y >= WORD_MAX
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[allow(clippy::identity_op)] // the terms of eq 4.7 written out
    fn proportional_difference_matches_eq_4_7() {
        // eq 4.7: y = Kp e[n] + Kd (e[n] - e[n-1]).
        let mut f = PidCard::new(3, 0, 5, 0).unwrap();
        assert_eq!(f.update(2), 3 * 2 + 5 * 2);
        assert_eq!(f.update(3), 3 * 3 + 5 * 1);
        assert_eq!(f.update(3), 3 * 3);
    }

    #[test]
    fn finite_window_forgets_after_lim_plus_one_samples() {
        // eq 4.5: a constant error's accumulated sum stops growing after lim + 1 samples.
        let mut f = PidCard::new(0, 256, 0, 3).unwrap();
        let ys: Vec<i64> = (0..8).map(|_| f.update(10)).collect();
        assert_eq!(ys, vec![10, 20, 30, 40, 40, 40, 40, 40]);
    }

    #[test]
    fn output_saturates_at_16_bits() {
        let mut f = PidCard::new(25000, 0, 0, 0).unwrap();
        assert_eq!(f.update(100), WORD_MAX);
        assert_eq!(f.update(-100), WORD_MIN);
    }

    #[test]
    fn gains_out_of_range_are_refused() {
        assert!(PidCard::new(-1, 0, 0, 0).is_err());
        assert!(PidCard::new(0, 0, 40000, 0).is_err());
    }
}
