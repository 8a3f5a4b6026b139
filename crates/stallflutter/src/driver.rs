//! Prescribed-motion driver: the airfoil pitching sinusoidally in a uniform flow, aerodynamic
//! model alone (no structure), run to a converged periodic cycle. Its comparison with measured
//! loops (NASA TM-84245, McAlister et al. 1982) is [`crate::measured::frame`].
//!
//! # Motion
//!
//! Pitch angle `theta(t) = theta_0 + theta_1 sin(phi)`, `phi = omega t - pi/2` (phase in
//! degrees in the outputs, `-90` = minimum incidence, as in the measured frames), about an axis
//! at `x_p` (fraction of chord from the leading edge), with reduced frequency
//! `k = omega b / U` (`b = c/2`). Time is in seconds; one cycle is `T = 2 pi / omega`, i.e.
//! `2 pi / k` semichords travelled.
//!
//! # Inputs of the aerodynamic model
//!
//! The Beddoes–Leishman inputs are the angle of attack and the dimensionless pitch rate
//! `q = theta' c / U` at the model's reference point, the quarter chord (its circulatory input
//! `alpha + q/2` is the downwash angle at the three-quarter chord). Rotation about `x_p` gives
//! the quarter chord a plunge-like downward velocity `h'_qc = (0.25 - x_p) c theta'`, so, as for
//! plunge in Eq. 2,
//!
//! ```text
//! alpha  = theta + atan(r),  r = (0.25 - x_p) c theta' / U
//! q      = theta' c / U
//! alpha' = theta' + (0.25 - x_p) (c / U) theta'' / (1 + r^2)
//! ```
//!
//! all exact from the prescribed motion (no differencing). The three-quarter-chord downwash is
//! then `theta + (0.75 - x_p) q` to first order, as it must be. For `x_p = 0.25`, `alpha = theta`
//! exactly (pure pitch; tested).
//!
//! # Outputs and sign conventions
//!
//! `Cn` (normal force, positive towards the suction side at positive incidence), `Ct`
//! (chordwise force, positive towards the leading edge), `Cm` about the quarter chord (nose up
//! positive) — all as returned by the model ([`AeroModel::loads`]); `Cl` is the model's lift
//! (`Cn cos(alpha) + Ct sin(alpha)` for BL with the standard A6 reading), and the pressure-drag
//! estimate is `Cd = Cn sin(alpha) - Ct cos(alpha)` (positive downstream). Both project on the
//! direction of the relative flow at the quarter chord, `alpha`, which equals the free-stream
//! direction for pitch about the quarter chord; for other axes they differ by `atan(r)`. The
//! moment about the pitch axis is `Cm_axis = Cm + Cn (x_p - 0.25)`.
//!
//! # Integration
//!
//! ETDRK4 on `x' = L x + N(t, x)` with the model's stiff diagonal `L` treated exactly, using the
//! coefficient machinery of [`crate::integrate`] (stages at `t + h/2` and `t + h` see the motion at
//! those times). The discrete mode is frozen over a step (continuous counters advanced within
//! it by [`AeroModel::advance`]) and updated at the step end by [`AeroModel::update_mode`] from the
//! mode at the step start and `dt` (which advances `tau_v` itself), exactly as in
//! [`crate::integrate::simulate`]. The run starts from the model's steady state at the minimum
//! incidence and stops when two consecutive cycles agree (see [`DriverOptions`]).

use crate::aero::{AeroInput, AeroModel, Branch, FlowPhase, MAX_AERO_STATES};
use crate::error::check_finite;
use crate::integrate::{etdrk4_step, Coef, Stage};
use crate::{Error, Result};
use serde::Serialize;
use std::f64::consts::PI;

/// A sinusoidal pitching motion `theta = mean + amplitude sin(phi)` about an axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PitchingMotion {
    /// Mean incidence `theta_0` (deg).
    pub mean_deg: f64,
    /// Amplitude `theta_1` (deg), >= 0.
    pub amplitude_deg: f64,
    /// Reduced frequency `k = omega b / U` (`b` the semichord), > 0.
    pub reduced_frequency: f64,
    /// Pitch axis `x_p`, fraction of chord from the leading edge (0.25 = quarter chord).
    pub axis: f64,
}

impl PitchingMotion {
    /// Check the motion; errors name `motion.<field>`.
    pub fn validate(&self) -> Result<()> {
        check_finite("motion.mean_deg", self.mean_deg)?;
        check_finite("motion.amplitude_deg", self.amplitude_deg)?;
        check_finite("motion.reduced_frequency", self.reduced_frequency)?;
        check_finite("motion.axis", self.axis)?;
        if self.amplitude_deg < 0.0 {
            return Err(Error::invalid("motion.amplitude_deg", "must be >= 0"));
        }
        if self.mean_deg.abs() + self.amplitude_deg >= 90.0 {
            return Err(Error::invalid(
                "motion.amplitude_deg",
                "|mean| + amplitude must stay below 90 deg",
            ));
        }
        if !(self.reduced_frequency > 0.0 && self.reduced_frequency <= 2.0) {
            return Err(Error::invalid(
                "motion.reduced_frequency",
                format!("must be in (0, 2], got {}", self.reduced_frequency),
            ));
        }
        if !(-1.0..=2.0).contains(&self.axis) {
            return Err(Error::invalid(
                "motion.axis",
                format!(
                    "must be within [-1, 2] chords of the leading edge, got {}",
                    self.axis
                ),
            ));
        }
        Ok(())
    }
}

/// Settings of a driver run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DriverOptions {
    /// Steps per cycle; `None` = automatic: `max(min_steps_per_cycle, ceil(2 pi / (k ds)))`
    /// with `ds` = [`DriverOptions::step_semichords`].
    pub steps_per_cycle: Option<usize>,
    /// Target step in semichords travelled for the automatic choice (default 0.01; see
    /// `docs/validation.md` for the step-convergence measurement).
    pub step_semichords: f64,
    /// Smallest automatic number of steps per cycle (default 1000).
    pub min_steps_per_cycle: usize,
    /// Cycles always run before testing convergence (>= 2; default 3).
    pub min_cycles: usize,
    /// Largest number of cycles (default 60).
    pub max_cycles: usize,
    /// Converged when `max |C_j - C_{j-1}|` over the cycle's samples of `Cn`, `Cm` and `Cl` is
    /// below this (default 1e-6).
    pub tolerance: f64,
}

impl Default for DriverOptions {
    fn default() -> Self {
        Self {
            steps_per_cycle: None,
            step_semichords: 0.01,
            min_steps_per_cycle: 1000,
            min_cycles: 3,
            max_cycles: 60,
            tolerance: 1e-6,
        }
    }
}

impl DriverOptions {
    /// Steps per cycle for reduced frequency `k`.
    pub fn steps_for(&self, k: f64) -> usize {
        match self.steps_per_cycle {
            Some(n) => n,
            None => {
                let n = (2.0 * PI / (k * self.step_semichords)).ceil();
                (n.min(1e7) as usize).max(self.min_steps_per_cycle)
            }
        }
    }

    fn validate(&self) -> Result<()> {
        if let Some(n) = self.steps_per_cycle {
            if !(16..=10_000_000).contains(&n) {
                return Err(Error::invalid(
                    "driver.steps_per_cycle",
                    format!("must be in [16, 1e7], got {n}"),
                ));
            }
        }
        crate::error::check_positive("driver.step_semichords", self.step_semichords)?;
        crate::error::check_positive("driver.tolerance", self.tolerance)?;
        if self.min_cycles < 2 {
            return Err(Error::invalid("driver.min_cycles", "must be >= 2"));
        }
        if self.max_cycles < self.min_cycles || self.max_cycles > 10_000 {
            return Err(Error::invalid(
                "driver.max_cycles",
                "must be >= min_cycles and <= 10000",
            ));
        }
        Ok(())
    }
}

/// Column names of a cycle (`cycle.csv` of `stallflutter pitching --out`): the fields of
/// [`CycleSample`] in order, units in the names where they have one.
pub const CYCLE_COLUMNS: [&str; 14] = [
    "phase_deg",
    "t_s",
    "pitch_deg",
    "alpha_deg",
    "q",
    "cn",
    "ct",
    "cl",
    "cd",
    "cm",
    "cm_axis",
    "cn_prime",
    "f_a",
    "flow_phase",
];

/// One sample of the cycle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CycleSample {
    /// Phase `phi` (deg), from -90 (minimum incidence) to 270.
    pub phase_deg: f64,
    /// Time since the start of the cycle (s).
    pub t_s: f64,
    /// Pitch angle `theta` (deg).
    pub pitch_deg: f64,
    /// Angle of attack at the quarter chord, the model's input `alpha` (deg).
    pub alpha_deg: f64,
    /// Dimensionless pitch rate `q = theta' c / U`.
    pub q: f64,
    /// Normal-force coefficient.
    pub cn: f64,
    /// Chordwise-force coefficient (positive towards the leading edge).
    pub ct: f64,
    /// Lift coefficient.
    pub cl: f64,
    /// Pressure-drag estimate `Cn sin(alpha) - Ct cos(alpha)`.
    pub cd: f64,
    /// Pitching moment about the quarter chord (nose up positive).
    pub cm: f64,
    /// Pitching moment about the pitch axis, `Cm + Cn (x_p - 0.25)`.
    pub cm_axis: f64,
    /// Lagged normal force `Cn'` (model diagnostic).
    pub cn_prime: f64,
    /// Delayed separation point `f_a` (model diagnostic).
    pub f_a: f64,
    /// Flow phase of the model.
    pub flow_phase: FlowPhase,
}

impl CycleSample {
    /// The numeric fields in the order of [`CYCLE_COLUMNS`] (all but the flow phase).
    pub fn values(&self) -> [f64; 13] {
        [
            self.phase_deg,
            self.t_s,
            self.pitch_deg,
            self.alpha_deg,
            self.q,
            self.cn,
            self.ct,
            self.cl,
            self.cd,
            self.cm,
            self.cm_axis,
            self.cn_prime,
            self.f_a,
        ]
    }
}

/// Extremes and means over the converged cycle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CycleSummary {
    /// Largest Cl.
    pub cl_max: f64,
    /// Smallest Cl.
    pub cl_min: f64,
    /// Largest Cn.
    pub cn_max: f64,
    /// Smallest Cm (quarter chord): the moment stall peak.
    pub cm_min: f64,
    /// Largest Cm (quarter chord).
    pub cm_max: f64,
    /// Largest Cd.
    pub cd_max: f64,
    /// Cycle mean of Cl.
    pub cl_mean: f64,
    /// Cycle mean of Cd.
    pub cd_mean: f64,
    /// Cycle mean of Cm (quarter chord).
    pub cm_mean: f64,
    /// Aerodynamic damping of the pitch motion about the axis,
    /// `-(1 / (pi theta_1^2)) * integral Cm_axis d(theta)` over the cycle (theta in rad),
    /// positive = the flow takes energy from the motion; `NaN` for zero amplitude.
    pub pitch_damping: f64,
}

/// A converged pitching cycle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PitchingCycle {
    /// The motion.
    pub motion: PitchingMotion,
    /// Airspeed U (m/s) of the model.
    pub speed_m_s: f64,
    /// Chord c (m).
    pub chord_m: f64,
    /// Circular frequency `omega = 2 k U / c` (rad/s).
    pub omega_rad_s: f64,
    /// Period (s).
    pub period_s: f64,
    /// Steps per cycle used.
    pub steps_per_cycle: usize,
    /// Cycles run (the last one is reported).
    pub cycles: usize,
    /// Whether the last two cycles agree within the tolerance.
    pub converged: bool,
    /// `max |C_j - C_{j-1}|` of Cn, Cm and Cl over the samples of the last two cycles.
    pub cycle_difference: f64,
    /// Extremes and means of the last cycle.
    pub summary: CycleSummary,
    /// The last cycle, `steps_per_cycle + 1` samples from phase -90 to 270 deg (closed loop).
    pub samples: Vec<CycleSample>,
}

/// The prescribed motion prepared for one airspeed and chord.
#[derive(Debug, Clone, Copy)]
pub struct Kinematics {
    theta0: f64,
    theta1: f64,
    omega: f64,
    speed: f64,
    chord: f64,
    /// `0.25 - x_p`.
    lever: f64,
}

impl Kinematics {
    /// Prepare `motion` for airspeed `speed` (m/s) and chord `chord` (m).
    pub fn new(motion: &PitchingMotion, speed: f64, chord: f64) -> Self {
        Self {
            theta0: motion.mean_deg.to_radians(),
            theta1: motion.amplitude_deg.to_radians(),
            omega: 2.0 * motion.reduced_frequency * speed / chord,
            speed,
            chord,
            lever: 0.25 - motion.axis,
        }
    }

    /// Circular frequency `omega` (rad/s).
    pub fn omega(&self) -> f64 {
        self.omega
    }

    /// Phase `phi = omega t - pi/2` (rad) at time `t` (s).
    pub fn phase(&self, t: f64) -> f64 {
        self.omega * t - 0.5 * PI
    }

    /// Pitch angle `theta` (rad) and the model's inputs at time `t` (s): see the module
    /// documentation for the formulas.
    pub fn at(&self, t: f64) -> (f64, AeroInput) {
        let (s, c) = self.phase(t).sin_cos();
        let th = self.theta0 + self.theta1 * s;
        let thd = self.theta1 * self.omega * c;
        let thdd = -self.theta1 * self.omega * self.omega * s;
        let r = self.lever * self.chord * thd / self.speed;
        let alpha = th + r.atan();
        let alpha_dot = thd + self.lever * self.chord * thdd / self.speed / (1.0 + r * r);
        (
            th,
            AeroInput {
                alpha,
                q: thd * self.chord / self.speed,
                alpha_dot,
            },
        )
    }
}

type AeroVec = [f64; MAX_AERO_STATES];

struct Stepper<'a, A: AeroModel> {
    aero: &'a A,
    n: usize,
    h: f64,
    l: AeroVec,
    coef: [Coef; MAX_AERO_STATES],
}

impl<'a, A: AeroModel> Stepper<'a, A> {
    fn new(aero: &'a A, h: f64, mode: &A::Mode) -> Self {
        let mut s = Self {
            aero,
            n: aero.n_states(),
            h,
            l: [0.0; MAX_AERO_STATES],
            coef: [Coef::default(); MAX_AERO_STATES],
        };
        s.set_mode(mode, true);
        s
    }

    fn set_mode(&mut self, mode: &A::Mode, all: bool) {
        let mut l = [0.0; MAX_AERO_STATES];
        self.aero.stiff_diagonal(mode, &mut l);
        for i in 0..self.n {
            if all || l[i] != self.l[i] {
                self.coef[i] = Coef::new(l[i], self.h);
            }
        }
        self.l = l;
    }

    #[inline]
    fn nonlinear(&self, x: &AeroVec, input: &AeroInput, mode: &A::Mode, out: &mut AeroVec) {
        self.aero
            .derivatives(x, input, mode, Branch::AsWritten, out);
        for i in 0..self.n {
            out[i] -= self.l[i] * x[i];
        }
    }
}

/// Run the pitching motion with the aerodynamic model `aero` (prepared for its airspeed) on a
/// section of chord `chord` (m) until the cycle converges or `opt.max_cycles` is reached.
///
/// Not converging is not an error: check [`PitchingCycle::converged`].
pub fn run_pitching<A: AeroModel>(
    aero: &A,
    chord: f64,
    motion: &PitchingMotion,
    opt: &DriverOptions,
) -> Result<PitchingCycle> {
    motion.validate()?;
    opt.validate()?;
    crate::error::check_positive("structure.chord_m", chord)?;
    let speed = aero.speed();
    crate::error::check_positive("speed", speed)?;
    let kin = Kinematics::new(motion, speed, chord);
    let nsteps = opt.steps_for(motion.reduced_frequency);
    let period = 2.0 * PI / kin.omega();
    let h = period / nsteps as f64;
    let n = aero.n_states();

    let mut x: AeroVec = [0.0; MAX_AERO_STATES];
    let (_, in0) = kin.at(0.0);
    let mut mode = aero.steady(in0.alpha, &mut x);
    let mut st = Stepper::new(aero, h, &mode);
    let mut n1 = [0.0; MAX_AERO_STATES];
    // Settle the mode at t = 0 with the true alpha' (the sign test needs it).
    if aero.update_mode(&x, &in0, &mut mode, 0.0) {
        st.set_mode(&mode, false);
    }
    st.nonlinear(&x, &in0, &mode, &mut n1);

    // `t` is the global time (s) for the motion; `i` the index within the cycle.
    let sample = |x: &AeroVec, mode: &A::Mode, i: usize, t: f64| -> CycleSample {
        let (th, inp) = kin.at(t);
        let ld = aero.loads(x, inp.alpha, inp.q, mode, Branch::AsWritten);
        let d = aero.diagnostics(x, &inp, mode);
        let (sa, ca) = inp.alpha.sin_cos();
        CycleSample {
            phase_deg: -90.0 + 360.0 * i as f64 / nsteps as f64,
            t_s: i as f64 * h,
            pitch_deg: th.to_degrees(),
            alpha_deg: inp.alpha.to_degrees(),
            q: inp.q,
            cn: ld.cn,
            ct: ld.ct,
            cl: ld.cl,
            cd: ld.cn * sa - ld.ct * ca,
            cm: ld.cm,
            cm_axis: ld.cm + ld.cn * (motion.axis - 0.25),
            cn_prime: d.cn_prime,
            f_a: d.f_a,
            flow_phase: d.phase,
        }
    };

    let mut prev: Vec<CycleSample> = Vec::new();
    let mut cur: Vec<CycleSample> = Vec::with_capacity(nsteps + 1);
    let mut cycles = 0;
    let mut diff = f64::INFINITY;
    let mut step_index: u64 = 0;
    loop {
        cur.clear();
        cur.push(sample(&x, &mode, 0, step_index as f64 * h));
        for i in 1..=nsteps {
            // Times from the integer step index: every cycle samples the same phases exactly.
            let t0 = step_index as f64 * h;
            let t_half = t0 + 0.5 * h;
            step_index += 1;
            let t1 = step_index as f64 * h;
            let (_, in_half) = kin.at(t_half);
            let (_, in_full) = kin.at(t1);
            let half = aero.advance(&mode, 0.5 * h);
            let full = aero.advance(&mode, h);
            let x_new = etdrk4_step(&st.coef, n, &x, &n1, |stage, xs, out| match stage {
                Stage::Half => st.nonlinear(xs, &in_half, &half, out),
                Stage::Full => st.nonlinear(xs, &in_full, &full, out),
            });
            if !x_new[..n].iter().all(|v| v.is_finite()) {
                return Err(Error::Numerical(format!(
                    "non-finite aerodynamic state in cycle {} at phase {:.2} deg",
                    cycles + 1,
                    kin.phase(t1).to_degrees()
                )));
            }
            x = x_new;
            for v in x[..n].iter_mut() {
                if v.abs() < 1e-250 {
                    *v = 0.0;
                }
            }
            // Mode update from the step's start over dt = h (advances tau_v itself).
            if aero.update_mode(&x, &in_full, &mut mode, h) {
                st.set_mode(&mode, false);
            }
            st.nonlinear(&x, &in_full, &mode, &mut n1);
            cur.push(sample(&x, &mode, i, t1));
        }
        cycles += 1;
        if !prev.is_empty() {
            diff = prev
                .iter()
                .zip(&cur)
                .map(|(a, b)| {
                    (a.cn - b.cn)
                        .abs()
                        .max((a.cm - b.cm).abs())
                        .max((a.cl - b.cl).abs())
                })
                .fold(0.0, f64::max);
        }
        if (cycles >= opt.min_cycles && diff < opt.tolerance) || cycles >= opt.max_cycles {
            break;
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    let summary = summarize(&cur[..nsteps], motion);
    Ok(PitchingCycle {
        motion: *motion,
        speed_m_s: speed,
        chord_m: chord,
        omega_rad_s: kin.omega(),
        period_s: period,
        steps_per_cycle: nsteps,
        cycles,
        converged: diff < opt.tolerance,
        cycle_difference: diff,
        summary,
        samples: cur,
    })
}

fn summarize(s: &[CycleSample], motion: &PitchingMotion) -> CycleSummary {
    let max = |f: fn(&CycleSample) -> f64| s.iter().map(f).fold(f64::NEG_INFINITY, f64::max);
    let min = |f: fn(&CycleSample) -> f64| s.iter().map(f).fold(f64::INFINITY, f64::min);
    let mean = |f: fn(&CycleSample) -> f64| s.iter().map(f).sum::<f64>() / s.len() as f64;
    // Energy integral: sum over the closed cycle of Cm_axis d(theta) (trapezoidal, periodic).
    let m = s.len();
    let mut work = 0.0;
    for i in 0..m {
        let a = &s[i];
        let b = &s[(i + 1) % m];
        work += 0.5 * (a.cm_axis + b.cm_axis) * (b.pitch_deg - a.pitch_deg).to_radians();
    }
    let th1 = motion.amplitude_deg.to_radians();
    CycleSummary {
        cl_max: max(|v| v.cl),
        cl_min: min(|v| v.cl),
        cn_max: max(|v| v.cn),
        cm_min: min(|v| v.cm),
        cm_max: max(|v| v.cm),
        cd_max: max(|v| v.cd),
        cl_mean: mean(|v| v.cl),
        cd_mean: mean(|v| v.cd),
        cm_mean: mean(|v| v.cm),
        pitch_damping: if th1 > 0.0 {
            -work / (PI * th1 * th1)
        } else {
            f64::NAN
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axis_at_quarter_chord_is_pure_pitch_and_offset_follows_the_formulas() {
        let m = PitchingMotion {
            mean_deg: 10.0,
            amplitude_deg: 5.0,
            reduced_frequency: 0.1,
            axis: 0.25,
        };
        let (u, c) = (100.0, 0.6);
        let k = Kinematics::new(&m, u, c);
        let w = 2.0 * 0.1 * u / c;
        for j in 0..50 {
            let t = j as f64 * 0.0037;
            let (th, inp) = k.at(t);
            let ph = w * t - 0.5 * PI;
            let th_ref = (10.0 + 5.0 * ph.sin()).to_radians();
            let thd = 5f64.to_radians() * w * ph.cos();
            // Pure pitch: alpha = theta, q = theta' c / U, alpha' = theta' (to roundoff).
            assert!((th - th_ref).abs() < 1e-14);
            assert_eq!(inp.alpha, th);
            assert!((inp.q - thd * c / u).abs() < 1e-14);
            assert!((inp.alpha_dot - thd).abs() < 1e-12);
        }
        // Leading-edge axis: the quarter chord sees the plunge-like velocity 0.25 c theta'.
        let k0 = Kinematics::new(&PitchingMotion { axis: 0.0, ..m }, u, c);
        let (th, inp) = k0.at(0.01);
        let ph = w * 0.01 - 0.5 * PI;
        let thd = 5f64.to_radians() * w * ph.cos();
        assert!((inp.alpha - th - (0.25 * c * thd / u).atan()).abs() < 1e-15);
        // alpha' against a central difference of alpha (step 1e-6 s: error ~1e-9 rad/s).
        let e = 1e-6;
        let fd = (k0.at(0.01 + e).1.alpha - k0.at(0.01 - e).1.alpha) / (2.0 * e);
        assert!((inp.alpha_dot - fd).abs() < 1e-6, "{} {fd}", inp.alpha_dot);
    }
}
