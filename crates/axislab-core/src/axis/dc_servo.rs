//! DC motor with a current amplifier and tachometer feedback: one axis of the UBC test bench.
//!
//! Figures 3.3-3.5 and appendix 3 (`rdyn.m`) of Seethaler (1993):
//! `I = sat((V - Ktsa ω) Ka, ±Imax)`, `dω/dt = (Kt I - Td)/Je`, `dθ/dt = Ke ω` with θ in encoder
//! counts (BLU). The amplifier may have a first-order bandwidth, `dI/dt = (sat(...) - I)/τ`.
//! The D/A converter and the encoder quantise; a disturbance torque is tabulated against time or
//! position; a clamp stops the axis from a given position on (the experiment of section 4.2.4).

use crate::axis::table::Table;
use crate::error::{invalid, non_negative, positive, Result};
use crate::integrate::{self, Method};

/// Physical constants of one axis, in SI units and BLU (Tables 4.2-4.3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DcServoParams {
    /// Motor torque constant `Kt` [N·m/A].
    pub torque_constant: f64,
    /// Equivalent inertia at the motor `Je` [kg·m²].
    pub inertia: f64,
    /// Amplifier transconductance `Ka` [A/V].
    pub amplifier_gain: f64,
    /// Tachometer feedback `Ktsa` [V/(rad/s)].
    pub tach_gain: f64,
    /// Encoder gain `Ke` [BLU/rad].
    pub encoder_gain: f64,
    /// Amplifier current limit `Imax` [A].
    pub current_limit: f64,
    /// Amplifier time constant [s]; 0 makes the current follow its command at once (Seethaler 1993, Fig 3.4).
    pub amplifier_time_constant: f64,
}

/// The UBC test bench's axis (Seethaler 1993, Tables 4.2-4.3): `Kt` = 0.2967 N·m/A, `Je` = 0.9636·10⁻³
/// kg·m², `Ka` = 13.6136 A/V, `Ktsa` = 0.047 V/(rad/s), `Ke` = 636.6198 BLU/rad, `Imax` = 10 A, and an
/// ideal (instant) current amplifier. Defined once here for every Rust test, example and benchmark.
pub const THESIS_AXIS: DcServoParams = DcServoParams {
    torque_constant: 0.2967,
    inertia: 0.9636e-3,
    amplifier_gain: 13.6136,
    tach_gain: 0.047,
    encoder_gain: 636.6198,
    current_limit: 10.0,
    amplifier_time_constant: 0.0,
};

/// The thesis's D/A converter (Seethaler 1993, Table 4.2 and `main.m`): `Kd` = 0.0049 V per count,
/// ±2048 counts (12 bits over ±10 V), rounded to whole counts.
pub const THESIS_DAC: Dac = Dac { gain: 0.0049, max_counts: 2048.0, quantize: true };

/// The thesis's encoder: whole counts, 1 BLU apart.
pub const THESIS_ENCODER: Encoder = Encoder { resolution: 1.0 };

impl DcServoParams {
    /// Check every constant, naming the axis in the message.
    pub fn validate(&self, axis: &str) -> Result<()> {
        positive(&format!("{axis} torque_constant"), self.torque_constant)?;
        positive(&format!("{axis} inertia"), self.inertia)?;
        positive(&format!("{axis} amplifier_gain"), self.amplifier_gain)?;
        non_negative(&format!("{axis} tach_gain"), self.tach_gain)?;
        positive(&format!("{axis} encoder_gain"), self.encoder_gain)?;
        positive(&format!("{axis} current_limit"), self.current_limit)?;
        non_negative(&format!("{axis} amplifier_time_constant"), self.amplifier_time_constant)?;
        Ok(())
    }

    /// Current-limited acceleration `α_max = Imax Kt Ke / Je` [BLU/s²] (Seethaler 1993, eq 3.6).
    pub fn max_acceleration(&self) -> f64 {
        self.current_limit * self.torque_constant * self.encoder_gain / self.inertia
    }
}

/// D/A converter: the filter output in counts, saturated at `±max_counts`, optionally rounded to whole
/// counts, times `gain` volts per count (`Kd`, `DAres` and `Vmax` of `main.m`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dac {
    /// Volts per count `Kd` [V].
    pub gain: f64,
    /// Saturation in counts (2048 for the thesis's ±10 V, 12-bit converter).
    pub max_counts: f64,
    /// Round to whole counts.
    pub quantize: bool,
}

impl Dac {
    /// Volts out for a filter output of `counts`.
    #[inline]
    pub fn volts(&self, counts: f64) -> f64 {
        let c = counts.clamp(-self.max_counts, self.max_counts);
        let c = if self.quantize { fast_round(c) } else { c };
        c * self.gain
    }
}

/// Incremental encoder: the controller sees `floor(θ / resolution) · resolution`; resolution 0 is ideal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Encoder {
    /// Counts are `resolution` BLU apart (1 BLU for the thesis's encoder); 0 disables quantisation.
    pub resolution: f64,
}

impl Encoder {
    /// The measured position [BLU].
    #[inline]
    pub fn measure(&self, theta: f64) -> f64 {
        if self.resolution > 0.0 {
            fast_floor(theta / self.resolution) * self.resolution
        } else {
            theta
        }
    }
}

/// `floor(x)` without a library call on baseline x86-64 (exact for |x| < 2^52; falls back beyond).
#[inline(always)]
fn fast_floor(x: f64) -> f64 {
    if x.abs() < 4.5e15 {
        let t = x as i64 as f64;
        if t > x {
            t - 1.0
        } else {
            t
        }
    } else {
        x.floor()
    }
}

/// `x.round()` (halves away from zero) without a library call; exact, since `x - trunc(x)` is exact.
#[inline(always)]
fn fast_round(x: f64) -> f64 {
    if x.abs() < 4.5e15 {
        let t = x as i64 as f64;
        let f = x - t;
        if f >= 0.5 {
            t + 1.0
        } else if f <= -0.5 {
            t - 1.0
        } else {
            t
        }
    } else {
        x.round()
    }
}

/// What a disturbance table is indexed by.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DisturbanceVariable {
    /// Time [s] since the start of the run.
    Time,
    /// Axis position [BLU].
    Position,
}

/// Disturbance torque `Td` [N·m] against time or position, piecewise linear.
#[derive(Debug, Clone, PartialEq)]
pub struct Disturbance {
    /// The table's abscissa.
    pub variable: DisturbanceVariable,
    /// The torque table.
    pub table: Table,
}

/// One simulated axis: the plant of Seethaler (1993), Fig 3.4, with saturation, optional amplifier lag, disturbance and clamp.
#[derive(Debug, Clone)]
pub struct DcServo {
    p: DcServoParams,
    disturbance: Option<Disturbance>,
    clamp: Option<f64>,
    clamp_direction: f64,
    clamped: bool,
    /// State `[ω (rad/s), θ (BLU), I (A)]`.
    state: [f64; 3],
    /// The bits of `(volts, dt, ω, θ)` and the substeps at which the last ideal RK2 step found itself at a
    /// fixed point (see [`Self::step_ideal_rk2`]), if it did.
    fixed_point: Option<([u64; 4], usize)>,
    /// The substeps of the ideal RK2 step composed into one linear map, for the `(dt, substeps)` it was
    /// made for (see [`Composed`]); made on the first step.
    composed: Option<Composed>,
}

/// `substeps` Heun substeps of the unsaturated ideal plant, `ω' = α (V − κ ω)`, `θ' = Ke ω`, composed
/// into one affine map of `(ω, θ, V)`: a substep of length `h` is `ω ← p ω + r V`,
/// `θ ← θ + q ω + s V` with `g = h α κ`, `p = 1 − g + g²/2`, `r = h α (1 − g/2)`, `q = h Ke (1 − g/2)`,
/// `s = h² α Ke / 2` (Heun's two stages written out), and the map is that substep applied `substeps`
/// times. It is exact arithmetic's Heun rule, so it differs from stepping the substeps one by one by
/// rounding only, and it takes two multiply-adds on the dependency chain where the substeps take six
/// stages with a division each.
///
/// It holds while no stage saturates the amplifier. For `0 ≤ g < 2` (checked when it is made) every
/// stage's current `Ka (V − κ ω)` has the first stage's sign and at most its magnitude: the substeps move
/// ω monotonically towards `V/κ` (`0 < p < 1`), and a predictor stage is `1 − g` of the way from
/// there. So a step whose first current is within the limit is unsaturated throughout. A step saturated
/// throughout has a constant acceleration `a`, where Heun's rule is exact: `ω ← ω + ΔT a`,
/// `θ ← θ + Ke (ΔT ω + a ΔT²/2)`. A step that crosses the limit is integrated substep by substep.
#[derive(Debug, Clone, Copy)]
struct Composed {
    /// `(dt, substeps)` the map is for, as bits.
    key: (u64, usize),
    /// `ω ← w_w ω + w_v V`, `θ ← θ + t_w ω + t_v V`; None when `g` is outside `[0, 2)`.
    map: Option<[f64; 4]>,
}

impl Composed {
    fn new(p: &DcServoParams, dt: f64, substeps: usize) -> Self {
        let h = dt / substeps as f64;
        let alpha = p.torque_constant * p.amplifier_gain / p.inertia;
        let g = h * alpha * p.tach_gain;
        let map = (g.is_finite() && (0.0..2.0).contains(&g)).then(|| {
            let (sp, sr) = (1.0 - g + 0.5 * g * g, h * alpha * (1.0 - 0.5 * g));
            let (sq, ss) = (h * p.encoder_gain * (1.0 - 0.5 * g), 0.5 * h * h * alpha * p.encoder_gain);
            // Apply the substep `substeps` times to the map (identity to start).
            let (mut ww, mut wv, mut tw, mut tv) = (1.0, 0.0, 0.0, 0.0);
            for _ in 0..substeps {
                (tw, tv) = (tw + sq * ww, tv + sq * wv + ss);
                (ww, wv) = (sp * ww, sp * wv + sr);
            }
            [ww, wv, tw, tv]
        });
        Composed { key: (dt.to_bits(), substeps), map }
    }
}

impl DcServo {
    /// An axis at rest at `theta0` [BLU]. `clamp` is the position from which the axis is held still.
    pub fn new(
        p: DcServoParams,
        theta0: f64,
        disturbance: Option<Disturbance>,
        clamp: Option<f64>,
        axis: &str,
    ) -> Result<Self> {
        p.validate(axis)?;
        if !theta0.is_finite() {
            return Err(invalid(format!("{axis} initial position"), theta0, "a finite number"));
        }
        if let Some(c) = clamp {
            if !c.is_finite() {
                return Err(invalid(format!("{axis} clamp position"), c, "a finite number"));
            }
        }
        let (clamp_direction, clamped) = match clamp {
            Some(c) if c == theta0 => (0.0, true),
            Some(c) => ((c - theta0).signum(), false),
            None => (0.0, false),
        };
        Ok(Self { p, disturbance, clamp, clamp_direction, clamped, state: [0.0, theta0, 0.0], fixed_point: None, composed: None })
    }

    /// Angular velocity ω [rad/s].
    pub fn omega(&self) -> f64 {
        self.state[0]
    }
    /// Position θ [BLU].
    pub fn theta(&self) -> f64 {
        self.state[1]
    }
    /// Motor current [A].
    pub fn current(&self) -> f64 {
        self.state[2]
    }
    /// Whether the clamp has caught the axis.
    pub fn is_clamped(&self) -> bool {
        self.clamped
    }
    /// The constants.
    pub fn params(&self) -> &DcServoParams {
        &self.p
    }

    #[inline(always)]
    fn commanded_current(&self, volts: f64, omega: f64) -> f64 {
        let i = (volts - self.p.tach_gain * omega) * self.p.amplifier_gain;
        i.clamp(-self.p.current_limit, self.p.current_limit)
    }

    #[inline(always)]
    fn disturbance_torque(&self, t: f64, theta: f64) -> f64 {
        match &self.disturbance {
            None => 0.0,
            Some(d) => match d.variable {
                DisturbanceVariable::Time => d.table.eval(t),
                DisturbanceVariable::Position => d.table.eval(theta),
            },
        }
    }

    /// Hold `volts` for `dt` seconds from time `t`, in `substeps` steps of `method`.
    #[inline]
    pub fn step(&mut self, volts: f64, t: f64, dt: f64, substeps: usize, method: Method) {
        if self.disturbance.is_none() && self.p.amplifier_time_constant == 0.0 && !self.clamped && method == Method::Rk2 {
            self.step_ideal_rk2(volts, dt, substeps);
        } else {
            self.fixed_point = None;
            self.step_general(volts, t, dt, substeps, method);
        }
    }

    /// The thesis's case: ideal current amplifier, no disturbance, Heun's rule on `[ω, θ]` in `substeps`
    /// substeps. A step whose amplifier does not saturate is one affine map ([`Composed`]); one that
    /// does is integrated substep by substep, with the arithmetic of [`Self::step_general`] without the
    /// disturbance and current states.
    ///
    /// An axis left at rest decays towards ω = 0 through the subnormal numbers, where every operation costs
    /// a microcode assist (about a hundred cycles), and settles on a subnormal ω that the step maps onto
    /// itself (`p ω == ω` once `(1 − p) ω` is below half its last place), leaving θ unchanged: an idle
    /// axis would then cost many times a moving one. The step is a pure function of
    /// `(volts, dt, substeps, ω, θ)`, so a step that returns its input bit for bit is remembered and a later
    /// step from the same bits with the same volts, `dt` and substeps is skipped, with bit-identical results.
    /// (`fixed_point` only ever describes the step just taken, so the current kept is the one it computed.)
    #[inline]
    fn step_ideal_rk2(&mut self, volts: f64, dt: f64, substeps: usize) {
        let (mut w, mut th) = (self.state[0], self.state[1]);
        match self.clamp {
            // No clamp: the loop carries nothing but the state (fewer live registers, no spills).
            None => {
                // Compared word by word with the registers (building the key as an array and comparing
                // it whole stalls on store forwarding, a fifth of an idle axis's step).
                if let Some(([v0, d0, w0, th0], m0)) = self.fixed_point {
                    if v0 == volts.to_bits() && d0 == dt.to_bits() && w0 == w.to_bits() && th0 == th.to_bits() && m0 == substeps {
                        return; // the state, current included, is what this step would compute
                    }
                }
                self.fixed_point = None;
                let key = (dt.to_bits(), substeps);
                let map = match self.composed {
                    Some(c) if c.key == key => c.map,
                    _ => {
                        let c = Composed::new(&self.p, dt, substeps);
                        self.composed = Some(c);
                        c.map
                    }
                };
                let (ka, ktsa, imax) = (self.p.amplifier_gain, self.p.tach_gain, self.p.current_limit);
                let first = (volts - ktsa * w) * ka;
                let (w1, th1) = match map {
                    Some([ww, wv, tw, tv]) if first.abs() <= imax => (ww * w + wv * volts, th + (tw * w + tv * volts)),
                    _ => self.step_at_limit(volts, dt, substeps, w, th, first, map.is_some()),
                };
                if w1.to_bits() == w.to_bits() && th1.to_bits() == th.to_bits() {
                    self.fixed_point = Some(([volts.to_bits(), dt.to_bits(), w.to_bits(), th.to_bits()], substeps));
                }
                (w, th) = (w1, th1);
            }
            Some(c) => {
                let h = dt / substeps as f64;
                for _ in 0..substeps {
                    (w, th) = self.heun(volts, h, w, th);
                    if (th - c) * self.clamp_direction >= 0.0 {
                        th = c;
                        w = 0.0;
                        self.clamped = true;
                        break;
                    }
                }
            }
        }
        self.state = [w, th, self.commanded_current(volts, w)];
    }

    /// `(ω, θ)` after an ideal RK2 step whose first stage's current `first` is past the limit (or whose
    /// substeps cannot be composed, `composed` false). At the limit the acceleration is constant; the
    /// stages' currents are affine in the stage (ω moves by `h a` each), so if the first and the last stage
    /// are past the limit on the same side every stage is, and the substeps sum to Heun's exact answer for
    /// a constant acceleration. A step that crosses the limit takes its substeps one by one.
    #[allow(clippy::too_many_arguments)]
    fn step_at_limit(&self, volts: f64, dt: f64, substeps: usize, w: f64, th: f64, first: f64, composed: bool) -> (f64, f64) {
        let (ka, ktsa, imax) = (self.p.amplifier_gain, self.p.tach_gain, self.p.current_limit);
        if composed {
            let accel = self.p.torque_constant * (first.signum() * imax) / self.p.inertia;
            let w_end = w + dt * accel;
            if (volts - ktsa * w_end) * ka * first.signum() >= imax {
                return (w_end, th + self.p.encoder_gain * (dt * w + 0.5 * accel * dt * dt));
            }
        }
        let h = dt / substeps as f64;
        let (mut w1, mut th1) = (w, th);
        for _ in 0..substeps {
            (w1, th1) = self.heun(volts, h, w1, th1);
        }
        (w1, th1)
    }

    /// One Heun step of `dω/dt = Kt sat(Ka (V - Ktsa ω))/Je`, `dθ/dt = Ke ω`.
    #[inline(always)]
    fn heun(&self, volts: f64, h: f64, w: f64, th: f64) -> (f64, f64) {
        let (kt, je, ke) = (self.p.torque_constant, self.p.inertia, self.p.encoder_gain);
        let (ka, ktsa, imax) = (self.p.amplifier_gain, self.p.tach_gain, self.p.current_limit);
        let accel = |w: f64| -> f64 {
            // Branches rather than f64::clamp: they predict well and keep selects off the dependency chain.
            let mut i = (volts - ktsa * w) * ka;
            if i > imax {
                i = imax;
            } else if i < -imax {
                i = -imax;
            }
            kt * i / je
        };
        let a1 = accel(w);
        let w1 = w + h * a1;
        let a2 = accel(w1);
        (w + 0.5 * h * (a1 + a2), th + 0.5 * h * (ke * w + ke * w1))
    }

    fn step_general(&mut self, volts: f64, t: f64, dt: f64, substeps: usize, method: Method) {
        let h = dt / substeps as f64;
        let tau = self.p.amplifier_time_constant;
        let mut y = self.state;
        for s in 0..substeps {
            let (this, clamped) = (&*self, self.clamped);
            let f = |tt: f64, y: &[f64; 3]| -> [f64; 3] {
                let icmd = this.commanded_current(volts, y[0]);
                let (i, di) = if tau > 0.0 { (y[2], (icmd - y[2]) / tau) } else { (icmd, 0.0) };
                if clamped {
                    [0.0, 0.0, di]
                } else {
                    let torque = this.p.torque_constant * i - this.disturbance_torque(tt, y[1]);
                    [torque / this.p.inertia, this.p.encoder_gain * y[0], di]
                }
            };
            integrate::step(method, &f, t + s as f64 * h, &mut y, h);
            if let Some(c) = self.clamp {
                if !self.clamped && (y[1] - c) * self.clamp_direction >= 0.0 {
                    y[1] = c;
                    self.clamped = true;
                }
            }
            if self.clamped {
                y[0] = 0.0;
            }
        }
        if tau == 0.0 {
            y[2] = self.commanded_current(volts, y[0]);
        }
        self.state = y;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn thesis() -> DcServoParams {
        THESIS_AXIS
    }

    #[test]
    fn max_acceleration_eq_3_6() {
        // α_max = Imax Kt Ke / Je = 10 * 0.2967 * 636.6198 / 0.9636e-3
        let a = thesis().max_acceleration();
        assert!((a - 1.960_2e6).abs() < 1e3, "{a}");
    }

    #[test]
    fn saturated_current_gives_constant_acceleration() {
        // 10 V with the axis at rest asks for 136 A: the amplifier gives 10 A, so ω grows at Kt Imax / Je
        // until the tachometer feedback pulls the command below the limit.
        let mut s = DcServo::new(thesis(), 0.0, None, None, "x").unwrap();
        s.step(10.0, 0.0, 1e-3, 3, Method::Rk2);
        let p = THESIS_AXIS;
        let expected = p.torque_constant * p.current_limit / p.inertia * 1e-3;
        assert!((s.omega() - expected).abs() < 1e-9 * expected);
        assert_eq!(s.current(), 10.0);
    }

    #[test]
    fn steady_speed_is_volts_over_tach() {
        // Unsaturated first-order velocity loop (eq 3.5): ω → V / Ktsa with τ1 = Je / (Ka Kt Ktsa).
        let mut s = DcServo::new(thesis(), 0.0, None, None, "x").unwrap();
        for k in 0..2000 {
            s.step(1.0, k as f64 * 5e-4, 5e-4, 3, Method::Rk4);
        }
        assert!((s.omega() - 1.0 / THESIS_AXIS.tach_gain).abs() < 1e-6);
    }

    #[test]
    fn fast_path_matches_the_general_step() {
        let mut a = DcServo::new(thesis(), 0.0, None, None, "x").unwrap();
        let mut b = a.clone();
        for k in 0..300 {
            let v = if k < 100 { 10.0 } else { -3.0 };
            a.step(v, k as f64 * 5e-4, 5e-4, 3, Method::Rk2);
            b.step_general(v, k as f64 * 5e-4, 5e-4, 3, Method::Rk2);
        }
        assert!((a.theta() - b.theta()).abs() < 1e-9 * b.theta().abs().max(1.0));
        assert!((a.omega() - b.omega()).abs() < 1e-9 * b.omega().abs().max(1.0));
        assert!((a.current() - b.current()).abs() < 1e-9 * THESIS_AXIS.current_limit);
    }

    /// Three plain Heun substeps (the thesis's program's RK2), the reference of the composed step.
    fn heun3(s: &DcServo, volts: f64, dt: f64, w: f64, th: f64) -> (f64, f64) {
        let (mut w, mut th) = (w, th);
        for _ in 0..3 {
            (w, th) = s.heun(volts, dt / 3.0, w, th);
        }
        (w, th)
    }

    /// The unclamped currents `Ka (V − κ ω)` of the six stages of three Heun substeps.
    fn stage_currents(volts: f64, dt: f64, w: f64) -> Vec<f64> {
        let p = THESIS_AXIS;
        let (h, mut w) = (dt / 3.0, w);
        let current = |w: f64| (volts - p.tach_gain * w) * p.amplifier_gain;
        let accel = |w: f64| p.torque_constant * current(w).clamp(-p.current_limit, p.current_limit) / p.inertia;
        let mut out = vec![];
        for _ in 0..3 {
            let w1 = w + h * accel(w);
            out.extend([current(w), current(w1)]);
            w += 0.5 * h * (accel(w) + accel(w1));
        }
        out
    }

    #[test]
    fn composed_step_is_heun_substeps_up_to_rounding() {
        // A driven axis, from rest through saturation (0.3 V and 10 V ask 4 A and 136 A at rest) and back.
        // A step whose six stages are all within the current limit, or all past it on one side, is within
        // a few roundings of three Heun substeps; a step that crosses the limit is those substeps exactly.
        let mut s = DcServo::new(thesis(), -500.0, None, None, "x").unwrap();
        let (dt, imax) = (5e-4, THESIS_AXIS.current_limit);
        let (mut within, mut beyond, mut crossing) = (0, 0, 0);
        for k in 0..2000 {
            let volts = [0.3, 10.0, -0.05, 0.0][(k / 500) % 4] + 1e-3 * (k % 7) as f64;
            let (w, th) = (s.omega(), s.theta());
            let (w3, th3) = heun3(&s, volts, dt, w, th);
            let stages = stage_currents(volts, dt, w);
            s.step(volts, k as f64 * dt, dt, 3, Method::Rk2);
            let close = |x: f64, r: f64| (x - r).abs() <= 1e-12 * r.abs().max(1.0);
            if stages.iter().all(|i| i.abs() <= imax) || stages.iter().all(|i| *i > imax) || stages.iter().all(|i| *i < -imax) {
                if stages[0].abs() <= imax {
                    within += 1;
                } else {
                    beyond += 1;
                }
                assert!(close(s.omega(), w3) && close(s.theta(), th3), "step {k}: ({}, {}) vs ({w3}, {th3})", s.omega(), s.theta());
            } else {
                crossing += 1;
                assert_eq!((s.omega().to_bits(), s.theta().to_bits()), (w3.to_bits(), th3.to_bits()), "step {k}");
            }
            assert_eq!(s.current().to_bits(), s.commanded_current(volts, s.omega()).to_bits(), "step {k}");
        }
        assert!(within > 1000 && beyond > 100 && crossing >= 2, "{within} within, {beyond} beyond, {crossing} crossing");
    }

    #[test]
    fn composed_step_refuses_a_stiff_substep() {
        // g = h α κ ≥ 2 (a tachometer gain 40 times the thesis's at ΔT = 2 ms): the substeps no longer move
        // ω monotonically, so the map is not made and every step is integrated substep by substep.
        let p = DcServoParams { tach_gain: 40.0 * THESIS_AXIS.tach_gain, ..THESIS_AXIS };
        assert!(Composed::new(&p, 2e-3, 3).map.is_none());
        assert!(Composed::new(&THESIS_AXIS, 2e-3, 3).map.is_some());
        let mut s = DcServo::new(p, 0.0, None, None, "x").unwrap();
        let (w3, th3) = heun3(&s, 0.01, 2e-3, 0.0, 0.0);
        s.step(0.01, 0.0, 2e-3, 3, Method::Rk2);
        assert_eq!((s.omega().to_bits(), s.theta().to_bits()), (w3.to_bits(), th3.to_bits()));
    }

    #[test]
    fn an_idle_axis_skips_only_steps_that_change_nothing() {
        // Driven, then left at 0 V: ω decays through the subnormal numbers onto a fixed point of the step.
        // Every step must give the bits the same step gives without the shortcut (a copy whose memory of
        // the fixed point is wiped), and the shortcut must have been taken (a subnormal ω is reached, and
        // held).
        let mut s = DcServo::new(thesis(), -500.0, None, None, "z").unwrap();
        let mut fresh = s.clone();
        for k in 0..40_000 {
            let volts = if k < 40 { 0.3 } else { 0.0 };
            s.step(volts, k as f64 * 5e-4, 5e-4, 3, Method::Rk2);
            fresh.fixed_point = None;
            fresh.step(volts, k as f64 * 5e-4, 5e-4, 3, Method::Rk2);
            assert_eq!((s.omega().to_bits(), s.theta().to_bits()), (fresh.omega().to_bits(), fresh.theta().to_bits()), "step {k}");
            assert_eq!(s.current().to_bits(), s.commanded_current(volts, s.omega()).to_bits(), "step {k}");
        }
        let w = s.omega();
        assert!(s.fixed_point.is_some());
        assert!(w != 0.0 && w.abs() < f64::MIN_POSITIVE, "ω = {w:e} is not subnormal");
        // A new command leaves the fixed point at once.
        s.step(1.0, 20.0, 5e-4, 3, Method::Rk2);
        assert!(s.fixed_point.is_none() && s.omega() > 1.0);
    }

    #[test]
    fn clamp_stops_the_axis() {
        let mut s = DcServo::new(thesis(), 0.0, None, Some(100.0), "x").unwrap();
        for k in 0..200 {
            s.step(2.0, k as f64 * 5e-4, 5e-4, 3, Method::Rk2);
        }
        assert!(s.is_clamped());
        assert_eq!(s.theta(), 100.0);
        assert_eq!(s.omega(), 0.0);
    }

    #[test]
    fn disturbance_torque_decelerates() {
        let d = Disturbance {
            variable: DisturbanceVariable::Time,
            table: Table::new("td", vec![0.0], vec![THESIS_AXIS.torque_constant]).unwrap(),
        };
        let mut s = DcServo::new(thesis(), 0.0, Some(d), None, "x").unwrap();
        // With zero volts the amplifier commands zero current at rest; Td = Kt * 1 A decelerates.
        s.step(0.0, 0.0, 1e-5, 1, Method::Rk4);
        assert!(s.omega() < 0.0);
    }

    #[test]
    fn dac_saturates_and_quantises() {
        let d = Dac { gain: 10.0 / 2048.0, ..THESIS_DAC };
        assert_eq!(d.volts(1e9), 10.0);
        assert_eq!(d.volts(-1e9), -10.0);
        assert_eq!(d.volts(10.4), 10.0 * 10.0 / 2048.0);
        assert_eq!(Encoder { resolution: 1.0 }.measure(-0.5), -1.0);
        for x in [-3.0, -2.5, -0.0, 0.0, 0.2, 7.0, 1e17, -1e17, 123456.789] {
            assert_eq!(fast_floor(x), x.floor());
            assert_eq!(fast_round(x), x.round());
        }
        for x in [0.5, -0.5, 1.5, -2.5, 0.49999999999999994, -0.49999999999999994, 2047.5] {
            assert_eq!(fast_round(x), x.round());
        }
    }
}
