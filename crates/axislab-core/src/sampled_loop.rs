//! A sampled-data loop: a discrete controller at period `T` around a plant held by a zero-order hold.
//!
//! The plant is given already discretised at `T / substeps` (exact ZOH, Oei (1996)
//! eqs 3.7-3.8), so that the output between controller samples is recorded too. The controller sees
//! the plant output at each sample, quantised by the encoder when a resolution is set, and its
//! command is clamped to the amplifier's limit before the hold. This is the loop behind the servo
//! card's step responses (Oei 1996 Figs 4.3-4.4) and Pasch's third-order families (Pasch 1984 Figs 34, 37, 39).

use crate::control::{DifferenceFeedback, DiscreteTf, PidCard};
use crate::budget;
use crate::ensure;
use crate::error::{all_finite, at_least, positive, Result};
use crate::lti::DiscreteLti;

/// The controller closing the loop.
#[derive(Debug, Clone)]
pub enum Controller {
    /// The servo card's integer filter (Oei 1996 eq 4.3). Errors are in encoder counts
    /// (`round(r·counts_per_unit) - floor(y·counts_per_unit)`); the 16-bit output is multiplied by
    /// `output_scale` to give the plant's input.
    Card {
        /// The filter and its state.
        filter: PidCard,
        /// Encoder counts per plant output unit.
        counts_per_unit: f64,
        /// Plant input per card output count.
        output_scale: f64,
    },
    /// Pasch's state feedback by backward differences (Pasch 1984 eq ii3), `u = K (r - f)`.
    Feedback(DifferenceFeedback),
    /// A discrete compensator on the error `r - y`.
    Filter(DiscreteTf),
}

/// How the loop is sampled and limited.
#[derive(Debug, Clone, Copy)]
pub struct LoopConfig {
    /// Plant steps per controller sample (≥ 1).
    pub substeps: usize,
    /// Symmetric limit on the plant input (`None`: unlimited).
    pub input_limit: Option<f64>,
    /// Encoder counts per output unit for the measurement of `Feedback` and `Filter` (`None`: exact).
    pub resolution: Option<f64>,
    /// A state beyond this magnitude ends the run as diverged.
    pub divergence_limit: f64,
}

/// How a loop run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LoopStatus {
    /// Every reference sample was run.
    Ok,
    /// A state exceeded the divergence limit at controller sample `sample`; the outputs stop there.
    Diverged {
        /// Index of the controller sample at which the bound was passed.
        sample: usize,
    },
}

/// The recorded run: `output` at every plant step, `command` and `saturated` at every controller sample.
#[derive(Debug, Clone)]
pub struct LoopRun {
    /// Plant output before each plant step (`samples × substeps` values, fewer when diverged).
    pub output: Vec<f64>,
    /// The plant input held over each controller sample.
    pub command: Vec<f64>,
    /// Whether the command was clamped (input limit, or the card's 16-bit output) at that sample.
    pub saturated: Vec<bool>,
    /// How the run ended.
    pub status: LoopStatus,
}

/// Run the loop over the controller-rate `reference`: the controller's law (Oei 1996 eq 4.3, Pasch 1984
/// eq ii3, or a discrete transfer function) sampled and held (zero-order hold, Oei 1996 eqs 3.7-3.8)
/// around the discretised plant.
///
/// The reference must be non-empty and finite (the error names `reference[i]`), the plant of order at
/// least 1; a run that would record more than [`budget::MAX_RUN_VALUES`] values
/// (`samples × substeps + 2 × samples`) is refused before anything is allocated.
pub fn run(plant: &mut DiscreteLti, controller: &mut Controller, reference: &[f64], cfg: &LoopConfig) -> Result<LoopRun> {
    budget::check_substeps("substeps", cfg.substeps)?;
    positive("divergence limit", cfg.divergence_limit)?;
    if let Some(l) = cfg.input_limit {
        positive("input limit", l)?;
    }
    if let Some(r) = cfg.resolution {
        positive("encoder resolution", r)?;
    }
    if let Controller::Card { counts_per_unit, output_scale, .. } = controller {
        positive("counts per unit", *counts_per_unit)?;
        crate::error::finite("output scale", *output_scale)?;
    }
    ensure!(plant.order() >= 1, "plant order", 0, "a plant with at least one state");
    at_least("reference", reference.len(), 1, "samples")?;
    all_finite("reference", reference)?;
    let (n, m) = (reference.len() as f64, cfg.substeps as f64);
    budget::check_run("reference", n * m + 2.0 * n, &format!("{n} samples x {m} substeps + 2 x {n}"))?;
    let n = reference.len();
    let mut out = LoopRun {
        output: Vec::with_capacity(n * cfg.substeps),
        command: Vec::with_capacity(n),
        saturated: Vec::with_capacity(n),
        status: LoopStatus::Ok,
    };
    let limit = cfg.input_limit.unwrap_or(f64::INFINITY);
    for (k, &r) in reference.iter().enumerate() {
        // The hold's input is applied after sampling, so the plant's direct term is not used.
        let y = plant.output(0.0);
        let measured = match cfg.resolution {
            Some(res) => (y * res).floor() / res,
            None => y,
        };
        let (raw, card_clamped) = match controller {
            Controller::Card { filter, counts_per_unit, output_scale } => {
                let e = (r * *counts_per_unit).round() as i64 - (y * *counts_per_unit).floor() as i64;
                let c = filter.update(e);
                (c as f64 * *output_scale, PidCard::is_saturated(c))
            }
            Controller::Feedback(f) => (f.update(r, measured), false),
            Controller::Filter(f) => (f.update(r - measured), false),
        };
        let u = raw.clamp(-limit, limit);
        if !u.is_finite() {
            // The law overflowed (a huge gain or coefficient): nothing non-finite is recorded.
            out.status = LoopStatus::Diverged { sample: k };
            break;
        }
        out.command.push(u);
        out.saturated.push(card_clamped || u != raw);
        let mut overflowed = false;
        for _ in 0..cfg.substeps {
            let y = plant.step(u);
            if !y.is_finite() {
                overflowed = true;
                break;
            }
            out.output.push(y);
        }
        if overflowed {
            out.status = LoopStatus::Diverged { sample: k };
            break;
        }
        let norm = plant.state_norm_inf();
        if !(norm <= cfg.divergence_limit) {
            out.status = LoopStatus::Diverged { sample: k };
            break;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An integrator x[k+1] = x[k] + T u[k] under proportional gain g: x[k] = 1 - (1 - gT)^k.
    #[test]
    fn proportional_loop_on_an_integrator() {
        let (t, g) = (0.1, 2.0);
        let mut plant = DiscreteLti::new(&[1.0], &[t], &[1.0], 0.0).unwrap();
        let mut c = Controller::Filter(DiscreteTf::new(&[g], &[1.0]).unwrap());
        let cfg = LoopConfig { substeps: 1, input_limit: None, resolution: None, divergence_limit: 1e9 };
        let run = run(&mut plant, &mut c, &[1.0; 20], &cfg).unwrap();
        for (k, y) in run.output.iter().enumerate() {
            assert!((y - (1.0 - (1.0 - g * t).powi(k as i32))).abs() < 1e-12);
        }
        assert_eq!(run.status, LoopStatus::Ok);
    }

    #[test]
    fn unstable_loop_is_reported_not_returned_as_nan() {
        let mut plant = DiscreteLti::new(&[1.0], &[1.0], &[1.0], 0.0).unwrap();
        let mut c = Controller::Filter(DiscreteTf::new(&[3.0], &[1.0]).unwrap());
        let cfg = LoopConfig { substeps: 1, input_limit: None, resolution: None, divergence_limit: 1e6 };
        let run = run(&mut plant, &mut c, &[1.0; 1000], &cfg).unwrap();
        assert!(matches!(run.status, LoopStatus::Diverged { .. }));
        assert!(run.output.iter().all(|y| y.is_finite()));
    }

    #[test]
    fn input_limit_clamps_and_flags() {
        let mut plant = DiscreteLti::new(&[1.0], &[0.01], &[1.0], 0.0).unwrap();
        let mut c = Controller::Filter(DiscreteTf::new(&[100.0], &[1.0]).unwrap());
        let cfg = LoopConfig { substeps: 1, input_limit: Some(5.0), resolution: None, divergence_limit: 1e6 };
        let run = run(&mut plant, &mut c, &[1.0; 3], &cfg).unwrap();
        assert_eq!(run.command[0], 5.0);
        assert!(run.saturated[0]);
    }
}
