//! Properties of the sampled move profiles and the shaper convolution (axislab_core::profile):
//! every move ends exactly on its distance, respects its limits (Oei 1996, section 4.4
//! for the trapezoid; the jerk-limited S-curve), is monotone and mirrors for negative distances.

use axislab_core::profile::{s_curve, shape, trapezoid, SCurve, Trapezoid};
use proptest::prelude::*;

/// Largest `|Δⁿx|/periodⁿ` over the samples: the mean of the n-th derivative over n periods.
fn max_difference(x: &[f64], order: usize, period: f64) -> f64 {
    let mut d = x.to_vec();
    for _ in 0..order {
        d = d.windows(2).map(|w| w[1] - w[0]).collect();
    }
    d.iter().fold(0.0_f64, |m, v| m.max(v.abs())) / period.powi(order as i32)
}

/// Rounding allowance for an n-th difference of samples of size `scale`.
fn rounding(scale: f64, order: usize, period: f64) -> f64 {
    4.0 * (1u32 << order) as f64 * f64::EPSILON * scale / period.powi(order as i32)
}

fn monotone(x: &[f64]) -> bool {
    x.windows(2).all(|w| w[1] >= w[0])
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn trapezoid_ends_on_distance_within_limits(
        d in 1e-3f64..10.0, a in 0.5f64..100.0, v in 0.1f64..20.0, neg in any::<bool>(),
    ) {
        let d = if neg { -d } else { d };
        let period = 1e-3;
        let p = trapezoid(d, a, v, period).unwrap();
        let plan = Trapezoid::new(d, a, v).unwrap();
        prop_assert_eq!(*p.position.last().unwrap(), d);
        prop_assert_eq!(p.position[0], 0.0);
        let t_end = (p.position.len() - 1) as f64 * period;
        prop_assert!(t_end >= plan.duration() - 1e-9 * period && t_end < plan.duration() + period);
        prop_assert!(p.velocity.iter().all(|w| w.abs() <= v));
        prop_assert!(max_difference(&p.position, 2, period) <= a * (1.0 + 1e-9) + rounding(d.abs(), 2, period));
        let forward: Vec<f64> = p.position.iter().map(|x| x * d.signum()).collect();
        prop_assert!(monotone(&forward));
        let back = trapezoid(-d, a, v, period).unwrap();
        prop_assert!(back.position.iter().zip(&p.position).all(|(b, f)| *b == -*f));
    }

    #[test]
    fn s_curve_ends_on_distance_within_limits(
        d in 1e-3f64..10.0, a in 0.5f64..100.0, v in 0.1f64..20.0, j in 1.0f64..5000.0, neg in any::<bool>(),
    ) {
        let d = if neg { -d } else { d };
        let period = 1e-3;
        let p = s_curve(d, a, v, j, period).unwrap();
        let plan = SCurve::new(d, a, v, j).unwrap();
        prop_assert_eq!(*p.position.last().unwrap(), d);
        prop_assert!(plan.peak_speed() <= v && plan.peak_acceleration() <= a);
        prop_assert!(p.velocity.iter().all(|w| w.abs() <= v));
        prop_assert!(max_difference(&p.position, 2, period) <= a * (1.0 + 1e-9) + rounding(d.abs(), 2, period));
        prop_assert!(max_difference(&p.position, 3, period) <= j * (1.0 + 1e-9) + rounding(d.abs(), 3, period));
        let forward: Vec<f64> = p.position.iter().map(|x| x * d.signum()).collect();
        prop_assert!(monotone(&forward));
        // The closed form is continuous: the state just before the end is (d, 0, 0) to first order.
        let end = plan.state(plan.duration() * (1.0 - 1e-12));
        prop_assert!((end.position - d).abs() <= 1e-9 * d.abs());
    }

    #[test]
    fn s_curve_approaches_the_trapezoid_as_jerk_grows(d in 0.1f64..5.0, a in 1.0f64..50.0, v in 0.5f64..10.0) {
        let t = Trapezoid::new(d, a, v).unwrap();
        let s = SCurve::new(d, a, v, 1e9 * a).unwrap();
        prop_assert!((s.duration() - t.duration()).abs() <= 1e-6 * t.duration());
        for k in 0..=20 {
            let time = t.duration() * k as f64 / 20.0;
            prop_assert!((s.state(time).position - t.state(time).position).abs() <= 1e-6 * d);
        }
    }

    #[test]
    fn shaping_keeps_the_final_value_and_adds_the_shaper_duration(
        x in proptest::collection::vec(-10.0f64..10.0, 1..200),
        a1 in 0.05f64..0.95, t2 in 0.0f64..0.05,
    ) {
        let period = 1e-3;
        let y = shape(&x, period, &[a1, 1.0 - a1], &[0.0, t2]).unwrap();
        let extra = (t2 / period).ceil() as usize;
        prop_assert!(y.len() == x.len() + extra || y.len() == x.len() + extra + 1);
        let last = *x.last().unwrap();
        prop_assert!((y.last().unwrap() - last).abs() <= 1e-12 * last.abs().max(1.0));
        prop_assert!(y.iter().all(|v| v.is_finite()));
    }
}
