//! Time stepping of the hybrid aeroelastic system.
//!
//! The continuous states obey `y' = L y + N(y)` with `L` diagonal: zero for the structure and
//! the (mode-dependent) decay rates of the aerodynamic lags. The non-circulatory BL states have
//! time constants of 0.07–0.6 ms against structural periods of ~0.3 s, so an explicit method
//! would need steps below ~0.2 ms. [`Scheme::Etdrk4`] (Cox & Matthews 2002, exponential time
//! differencing, 4th order) integrates `L` exactly and `N` with RK4-like stages, so the step is
//! set by the structural and dynamic-stall time scales only; it reduces to classical RK4 where
//! `L = 0` and preserves fixed points exactly. The discrete flow phase of the dynamic-stall
//! model is frozen during a step and updated at step boundaries (hybrid stepping); the vortex
//! counter `tau_v` advances exactly within the step.
//!
//! The scheme choice is justified by measurement in `docs/model.md`.

use crate::aero::{AeroModel, Branch};
use crate::response::{summarize, Summary};
use crate::system::{Eval, StateVec, System, MAX_STATES, N_STRUCT};
use serde::{Deserialize, Serialize};

/// Time-stepping scheme.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Scheme {
    /// Exponential time differencing RK4 with the diagonal `L` treated exactly (default).
    #[default]
    Etdrk4,
    /// Classical explicit RK4 on the whole system (reference; needs tiny steps).
    Rk4,
}

/// Initial disturbance, in the section's generalised coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Initial {
    /// Dimensionless plunge `hb` (the plunge is `h = L hb`, `L` per convention A1).
    pub hb: f64,
    /// Structural pitch `tb` (rad).
    pub tb: f64,
    /// Plunge rate `hb'` (1/s).
    pub hbd: f64,
    /// Pitch rate `tb'` (rad/s).
    pub tbd: f64,
}

/// Options of a time simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimOptions {
    /// Time step (s).
    pub dt: f64,
    /// Simulated duration (s).
    pub duration: f64,
    /// Store every n-th step in the time series (>= 1).
    pub output_every: usize,
    /// Fraction of the run at its end over which the summary is computed, in (0, 1].
    pub settle_fraction: f64,
    /// Initial disturbance.
    pub initial: Initial,
    /// Stop as diverging when `|tb|` exceeds this (rad).
    pub max_pitch: f64,
    /// Stop as diverging when `|hb|` exceeds this.
    pub max_plunge: f64,
    /// Scheme.
    pub scheme: Scheme,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self {
            dt: 1e-3,
            duration: 20.0,
            output_every: 1,
            settle_fraction: 0.5,
            initial: Initial {
                tb: 1f64.to_radians(),
                ..Initial::default()
            },
            max_pitch: std::f64::consts::FRAC_PI_2,
            max_plunge: 100.0,
            scheme: Scheme::Etdrk4,
        }
    }
}

/// Time series of a simulation (one entry per stored step). Angles in degrees.
#[derive(Debug, Clone, Default, Serialize)]
pub struct TimeSeries {
    /// Time (s).
    pub t: Vec<f64>,
    /// Plunge `hb` (dimensionless, positive down).
    pub plunge_hb: Vec<f64>,
    /// Plunge `h` (mm, positive down).
    pub plunge_mm: Vec<f64>,
    /// Structural pitch `tb` (deg).
    pub pitch_deg: Vec<f64>,
    /// Incidence `theta = tb + theta_p` (deg).
    pub incidence_deg: Vec<f64>,
    /// Angle of attack `alpha` (deg).
    pub alpha_deg: Vec<f64>,
    /// Plunge rate `h'` (mm/s).
    pub plunge_rate_mm_s: Vec<f64>,
    /// Pitch rate `tb'` (deg/s).
    pub pitch_rate_deg_s: Vec<f64>,
    /// Lift coefficient.
    pub cl: Vec<f64>,
    /// Moment coefficient about the elastic axis.
    pub cm_ea: Vec<f64>,
    /// Normal-force coefficient.
    pub cn: Vec<f64>,
    /// Lagged normal-force coefficient Cn'.
    pub cn_prime: Vec<f64>,
    /// Delayed separation point `f_a`.
    pub f_a: Vec<f64>,
    /// Vortex time `tau_v` (semichords).
    pub tau_v: Vec<f64>,
    /// Flow phase code (0 attached, 1 vortex shedding, 2 reattachment).
    pub phase: Vec<u8>,
}

impl TimeSeries {
    /// The float columns with their names (units in the names), in a fixed order: what
    /// `timeseries.csv` holds besides the flow phase.
    pub fn columns(&self) -> [(&'static str, &[f64]); 14] {
        [
            ("t_s", &self.t),
            ("plunge_hb", &self.plunge_hb),
            ("plunge_mm", &self.plunge_mm),
            ("pitch_deg", &self.pitch_deg),
            ("incidence_deg", &self.incidence_deg),
            ("alpha_deg", &self.alpha_deg),
            ("plunge_rate_mm_s", &self.plunge_rate_mm_s),
            ("pitch_rate_deg_s", &self.pitch_rate_deg_s),
            ("cl", &self.cl),
            ("cm_ea", &self.cm_ea),
            ("cn", &self.cn),
            ("cn_prime", &self.cn_prime),
            ("f_a", &self.f_a),
            ("tau_v", &self.tau_v),
        ]
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// True if empty.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    fn push<A: AeroModel>(
        &mut self,
        t: f64,
        sys: &System<A>,
        y: &StateVec,
        mode: &A::Mode,
        ev: &Eval,
    ) {
        let d = sys.diagnostics(y, mode, &ev.input);
        let l_mm = sys.plunge_length * 1e3;
        self.t.push(t);
        self.plunge_hb.push(y[0]);
        self.plunge_mm.push(y[0] * l_mm);
        self.pitch_deg.push(y[1].to_degrees());
        self.incidence_deg.push((y[1] + sys.preset).to_degrees());
        self.alpha_deg.push(ev.input.alpha.to_degrees());
        self.plunge_rate_mm_s.push(y[2] * l_mm);
        self.pitch_rate_deg_s.push(y[3].to_degrees());
        self.cl.push(ev.loads.cl);
        self.cm_ea.push(ev.loads.cm_ea);
        self.cn.push(ev.loads.cn);
        self.cn_prime.push(d.cn_prime);
        self.f_a.push(d.f_a);
        self.tau_v.push(d.tau_v);
        self.phase.push(d.phase.code());
    }
}

/// Result of a time simulation.
#[derive(Debug, Clone)]
pub struct Simulation {
    /// The stored time series (finite values only; a diverging run stops before the blow-up).
    pub series: TimeSeries,
    /// Summary over the settled part.
    pub summary: Summary,
    /// Steps taken.
    pub steps: usize,
    /// Final state (for continuation).
    pub final_state: StateVec,
}

/// `phi_1..phi_3` of exponential integrators at `z`.
fn phis(z: f64) -> [f64; 3] {
    if z.abs() < 0.5 {
        // Taylor series phi_k(z) = sum_j z^j / (j + k)!
        let mut out = [0.0; 3];
        for (k, o) in out.iter_mut().enumerate() {
            let mut fact = 1.0;
            for i in 1..=(k + 1) {
                fact *= i as f64;
            }
            let mut term = 1.0 / fact;
            let mut sum = term;
            for j in 1..20 {
                term *= z / (j + k + 1) as f64;
                sum += term;
            }
            *o = sum;
        }
        out
    } else {
        let e = z.exp();
        let p1 = (e - 1.0) / z;
        let p2 = (e - 1.0 - z) / (z * z);
        let p3 = (e - 1.0 - z - 0.5 * z * z) / (z * z * z);
        [p1, p2, p3]
    }
}

/// ETDRK4 coefficients of one diagonal entry for step `h` (shared with [`crate::driver`]).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Coef {
    e: f64,
    e2: f64,
    p2: f64,
    f1: f64,
    f2: f64,
    f3: f64,
}

impl Coef {
    /// Coefficients for the decay rate `c` (1/s) and step `h` (s).
    pub(crate) fn new(c: f64, h: f64) -> Self {
        let z = c * h;
        let [p1, p2, p3] = phis(z);
        let [q1, _, _] = phis(0.5 * z);
        Coef {
            e: z.exp(),
            e2: (0.5 * z).exp(),
            p2: 0.5 * h * q1,
            f1: h * (p1 - 3.0 * p2 + 4.0 * p3),
            f2: h * (p2 - 2.0 * p3),
            f3: h * (4.0 * p3 - p2),
        }
    }
}

/// A stepper holding the scheme coefficients for one system and step.
pub struct Stepper<'a, A: AeroModel> {
    sys: &'a System<A>,
    n: usize,
    h: f64,
    l: StateVec,
    coef: [Coef; MAX_STATES],
    scheme: Scheme,
}

impl<'a, A: AeroModel> Stepper<'a, A> {
    /// Prepare a stepper with step `h` (s) in `mode`.
    pub fn new(sys: &'a System<A>, h: f64, scheme: Scheme, mode: &A::Mode) -> Self {
        let mut s = Self {
            sys,
            n: sys.n_states(),
            h,
            l: [0.0; MAX_STATES],
            coef: [Coef::default(); MAX_STATES],
            scheme,
        };
        s.set_mode(mode);
        s
    }

    /// Recompute the coefficients for a new mode (only entries whose `L` changed).
    pub fn set_mode(&mut self, mode: &A::Mode) {
        let mut l = [0.0; MAX_STATES];
        if self.scheme == Scheme::Etdrk4 {
            self.sys.stiff_diagonal(mode, &mut l);
        }
        for i in 0..self.n {
            if l[i] != self.l[i] || self.coef[i].e == 0.0 {
                self.coef[i] = Coef::new(l[i], self.h);
            }
        }
        self.l = l;
    }

    #[inline]
    fn nonlinear(&self, y: &StateVec, mode: &A::Mode, out: &mut StateVec) -> Eval {
        let ev = self.sys.rhs(y, mode, Branch::AsWritten, out);
        for i in 0..self.n {
            out[i] -= self.l[i] * y[i];
        }
        ev
    }

    /// One step from `y` with the nonlinear part `n1 = N(y)` already known; returns the new
    /// state.
    #[inline]
    pub fn step(&self, y: &StateVec, n1: &StateVec, mode: &A::Mode) -> StateVec {
        let half = self.sys.aero.advance(mode, 0.5 * self.h);
        let full = self.sys.aero.advance(mode, self.h);
        etdrk4_step(&self.coef, self.n, y, n1, |stage, x, out| {
            let m = match stage {
                Stage::Half => &half,
                Stage::Full => &full,
            };
            self.nonlinear(x, m, out);
        })
    }
}

/// Where an ETDRK4 stage evaluates the nonlinear part: at the middle or the end of the step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Stage {
    /// `t + h/2` (stages 2 and 3).
    Half,
    /// `t + h` (stage 4).
    Full,
}

/// One ETDRK4 step (Cox & Matthews 2002) of `y' = L y + N(t, y)` with diagonal `L` (the
/// coefficients `c`, first `n` entries used), from `y` with `n1 = N(t, y)` known. `nonlinear`
/// evaluates `N` at a stage's time and state into its last argument.
#[inline]
pub(crate) fn etdrk4_step<const M: usize>(
    c: &[Coef; M],
    n: usize,
    y: &[f64; M],
    n1: &[f64; M],
    mut nonlinear: impl FnMut(Stage, &[f64; M], &mut [f64; M]),
) -> [f64; M] {
    let mut a = [0.0; M];
    let mut b = [0.0; M];
    let mut cc = [0.0; M];
    let mut na = [0.0; M];
    let mut nb = [0.0; M];
    let mut nc = [0.0; M];
    for i in 0..n {
        a[i] = c[i].e2 * y[i] + c[i].p2 * n1[i];
    }
    nonlinear(Stage::Half, &a, &mut na);
    for i in 0..n {
        b[i] = c[i].e2 * y[i] + c[i].p2 * na[i];
    }
    nonlinear(Stage::Half, &b, &mut nb);
    for i in 0..n {
        cc[i] = c[i].e2 * a[i] + c[i].p2 * (2.0 * nb[i] - n1[i]);
    }
    nonlinear(Stage::Full, &cc, &mut nc);
    let mut out = [0.0; M];
    for i in 0..n {
        out[i] =
            c[i].e * y[i] + c[i].f1 * n1[i] + 2.0 * c[i].f2 * (na[i] + nb[i]) + c[i].f3 * nc[i];
    }
    out
}

/// Simulate the system from the initial disturbance of `opt` (aero states settled at the
/// initial incidence).
pub fn simulate<A: AeroModel>(sys: &System<A>, opt: &SimOptions) -> Simulation {
    let i = opt.initial;
    let (y0, mode0) = sys.initial_state(i.hb, i.tb, i.hbd, i.tbd);
    simulate_from(sys, opt, y0, mode0)
}

/// Simulate the system from a given state and mode.
pub fn simulate_from<A: AeroModel>(
    sys: &System<A>,
    opt: &SimOptions,
    y0: StateVec,
    mode0: A::Mode,
) -> Simulation {
    let h = opt.dt;
    let nsteps = (opt.duration / h).round().max(1.0) as usize;
    let every = opt.output_every.max(1);
    let mut series = TimeSeries::default();
    let cap = nsteps / every + 1;
    for v in [
        &mut series.t,
        &mut series.plunge_hb,
        &mut series.plunge_mm,
        &mut series.pitch_deg,
        &mut series.incidence_deg,
        &mut series.alpha_deg,
        &mut series.plunge_rate_mm_s,
        &mut series.pitch_rate_deg_s,
        &mut series.cl,
        &mut series.cm_ea,
        &mut series.cn,
        &mut series.cn_prime,
        &mut series.f_a,
        &mut series.tau_v,
    ] {
        v.reserve(cap);
    }
    series.phase.reserve(cap);

    let mut y = y0;
    let mut mode = mode0;
    let mut stepper = Stepper::new(sys, h, opt.scheme, &mode);
    let mut n1 = [0.0; MAX_STATES];
    let mut ev = stepper.nonlinear(&y, &mode, &mut n1);
    // Settle the mode at t = 0 with the true alpha' (the sign test needs it).
    if sys
        .aero
        .update_mode(&y[N_STRUCT..], &ev.input, &mut mode, 0.0)
    {
        stepper.set_mode(&mode);
        ev = stepper.nonlinear(&y, &mode, &mut n1);
    }
    series.push(0.0, sys, &y, &mode, &ev);
    let n = sys.n_states();
    let mut diverged = false;
    let mut steps = 0;
    for k in 1..=nsteps {
        let y_new = stepper.step(&y, &n1, &mode);
        if !y_new[..n].iter().all(|v| v.is_finite())
            || y_new[1].abs() > opt.max_pitch
            || y_new[0].abs() > opt.max_plunge
        {
            diverged = true;
            break;
        }
        y = y_new;
        // Flush values below 1e-250 to zero: a long decay would otherwise reach subnormal
        // numbers, whose arithmetic is ~25x slower; the change is far below any tolerance.
        for v in y[..n].iter_mut() {
            if v.abs() < 1e-250 {
                *v = 0.0;
            }
        }
        steps = k;
        // Loads and alpha' at the step's end with the step's (advanced) mode, then the mode
        // update from the step's start over dt = h (it advances tau_v itself).
        ev = stepper.nonlinear(&y, &sys.aero.advance(&mode, h), &mut n1);
        if sys
            .aero
            .update_mode(&y[N_STRUCT..], &ev.input, &mut mode, h)
        {
            stepper.set_mode(&mode);
            ev = stepper.nonlinear(&y, &mode, &mut n1);
        }
        if k % every == 0 {
            series.push(k as f64 * h, sys, &y, &mode, &ev);
        }
    }
    let summary = summarize(&series, opt.settle_fraction, diverged);
    Simulation {
        series,
        summary,
        steps,
        final_state: y,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn phi_functions_are_continuous_across_the_series_switch() {
        for z in [-0.5 + 1e-12, -0.5 - 1e-12, 0.5 - 1e-12, 0.5 + 1e-12] {
            let a = phis(z);
            let b = phis(if z.abs() < 0.5 {
                z * (1.0 + 3e-12)
            } else {
                z * (1.0 - 3e-12)
            });
            for k in 0..3 {
                assert!((a[k] - b[k]).abs() < 1e-10, "z={z} k={k}");
            }
        }
        let p = phis(0.0);
        assert!((p[0] - 1.0).abs() < 1e-15 && (p[1] - 0.5).abs() < 1e-15);
        assert!((p[2] - 1.0 / 6.0).abs() < 1e-15);
    }

    #[test]
    fn etd_coefficients_reduce_to_rk4_weights_when_l_is_zero() {
        let c = Coef::new(0.0, 0.1);
        assert!((c.f1 - 0.1 / 6.0).abs() < 1e-15);
        assert!((c.f2 - 0.1 / 6.0).abs() < 1e-15);
        assert!((c.f3 - 0.1 / 6.0).abs() < 1e-15);
        assert!((c.p2 - 0.05).abs() < 1e-15);
    }
}
