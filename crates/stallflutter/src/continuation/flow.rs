//! The flow map of the hybrid aeroelastic system, with the discrete switches of the
//! Beddoes–Leishman logic located inside the time step.
//!
//! The library's time stepping ([`crate::integrate`]) freezes the BL flow phase over a step and
//! updates it at the step's end, so a switch (vortex onset at `|Cn'| = Cn1`, the sign change of
//! `alpha alpha'` in the vortex phase, the `tau_v` thresholds, reattachment at `f_a = 0.7`)
//! happens at the first step boundary after the switching condition is met. As a function of
//! the initial state, that flow map is *discontinuous*: when a switch moves from one boundary to
//! the next, the end state jumps by `h` times the jump of the vector field. A finite-difference
//! Jacobian of such a map either misses the switching-time sensitivity (the saltation term) or,
//! when a perturbation moves a switch across a boundary, is garbage.
//!
//! [`flow`] therefore integrates with the library's ETDRK4 [`Stepper`] and, whenever the mode
//! update at a step's end would change the *discrete signature* of the mode (phase, `tau_v`
//! running, `Cv` active, the scheduled time constants `T_f`, `T_v`, the static/dynamic break
//! angle), locates the switching instant inside the step: bisection on the sub-step fraction
//! with the mode update evaluated on the cubic Hermite interpolant of the step (end states and
//! derivatives), to 1e-13 of the step. The step is then split there: the first part is
//! integrated with the old mode, the rest with the new one. The resulting map is piecewise
//! smooth with switching times that depend smoothly on the initial state, so a
//! finite-difference Jacobian over the whole period contains the saltation terms of every
//! switch. The continuous re-freezing of the break angle `alpha_1(f_a)` in the vortex phase at
//! step boundaries is kept as in the simulation (it is smooth in the initial state).
//!
//! This is the only function of the continuation that touches the integrator.

use crate::aero::{AeroModel, AnyAero, AnyMode, Branch};
use crate::integrate::{Scheme, Stepper};
use crate::system::{StateVec, System, MAX_STATES, N_STRUCT};

/// The system type the continuation works on.
pub(crate) type Sys = System<AnyAero>;

/// Bisection of a switching instant: iterations and relative tolerance (of the step).
const BISECT_ITERS: usize = 60;
const BISECT_TOL: f64 = 1e-13;

/// The discrete part of a mode: what, when it changes, makes the vector field jump.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Signature {
    phase: u8,
    running: bool,
    cv_active: bool,
    tf: u64,
    tv: u64,
    alpha1_static: bool,
}

/// The static break angle `alpha_10` (deg) of the system's BL model (NaN without BL).
pub(crate) fn static_alpha1(sys: &Sys) -> f64 {
    sys.aero
        .as_bl()
        .map(|bl| bl.params().alpha1_deg)
        .unwrap_or(f64::NAN)
}

/// The discrete signature of `mode` (`None` for models without discrete state); `alpha10` is
/// [`static_alpha1`].
pub(crate) fn signature(alpha10: f64, mode: &AnyMode) -> Option<Signature> {
    match mode {
        AnyMode::Bl(m) => Some(Signature {
            phase: m.phase.code(),
            running: m.tau_running,
            cv_active: m.cv_active,
            tf: m.tf.to_bits(),
            tv: m.tv.to_bits(),
            alpha1_static: m.alpha1_deg == alpha10,
        }),
        #[allow(unreachable_patterns)]
        _ => None,
    }
}

/// How a flow is stopped.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Stop {
    /// After `steps` equal steps covering `period` seconds.
    Time {
        /// Duration (s).
        period: f64,
        /// Number of steps.
        steps: usize,
    },
    /// At the first upward crossing of the structural pitch through `pitch` (rad) after
    /// `min_time`, with steps of `h` (s); fails after `max_time`.
    Section {
        /// Step (s).
        h: f64,
        /// Section value of the structural pitch `tb` (rad).
        pitch: f64,
        /// Earliest crossing time (s).
        min_time: f64,
        /// Latest time (s).
        max_time: f64,
    },
}

/// Extremes of the structural displacements over a flow (refined inside each step with the
/// cubic Hermite interpolant).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Track {
    /// Minimum / maximum structural pitch `tb` (rad).
    pub pitch: [f64; 2],
    /// Minimum / maximum plunge `hb`.
    pub plunge: [f64; 2],
    /// Minimum / maximum angle of attack (rad), at the step ends.
    pub alpha: [f64; 2],
    /// Largest `|Cn'|` (the BL vortex-onset variable, `x9`), at the step ends; 0 without BL.
    pub cn_prime: f64,
}

impl Track {
    fn new(sys: &Sys, y: &StateVec) -> Self {
        let mut t = Self {
            pitch: [y[1], y[1]],
            plunge: [y[0], y[0]],
            alpha: [f64::INFINITY, f64::NEG_INFINITY],
            cn_prime: 0.0,
        };
        t.point(sys, y);
        t
    }

    /// Include the angle of attack and `|Cn'|` at `y`.
    fn point(&mut self, sys: &Sys, y: &StateVec) {
        let (a, _) = sys.kinematics(y);
        self.alpha[0] = self.alpha[0].min(a);
        self.alpha[1] = self.alpha[1].max(a);
        if sys.aero.as_bl().is_some_and(|bl| bl.n_states() == 12) {
            self.cn_prime = self.cn_prime.max(y[N_STRUCT + 8].abs());
        }
    }

    /// Include the segment from `(ya, fa)` to `(yb, fb)` of length `len` (s).
    fn segment(&mut self, ya: &StateVec, fa: &StateVec, yb: &StateVec, fb: &StateVec, len: f64) {
        for (pos, out) in [(1usize, &mut self.pitch), (0usize, &mut self.plunge)] {
            let (p0, p1) = (ya[pos], yb[pos]);
            let (d0, d1) = (len * fa[pos], len * fb[pos]);
            out[0] = out[0].min(p1);
            out[1] = out[1].max(p1);
            if d0 * d1 < 0.0 {
                // p(s) = h00 p0 + h10 d0 + h01 p1 + h11 d1; p'(s) = a s^2 + b s + c.
                let a = 6.0 * p0 + 3.0 * d0 - 6.0 * p1 + 3.0 * d1;
                let b = -6.0 * p0 - 4.0 * d0 + 6.0 * p1 - 2.0 * d1;
                let c = d0;
                for s in quadratic_roots(a, b, c) {
                    if s > 0.0 && s < 1.0 {
                        let v = hermite1(p0, d0, p1, d1, s);
                        out[0] = out[0].min(v);
                        out[1] = out[1].max(v);
                    }
                }
            }
        }
    }
}

fn quadratic_roots(a: f64, b: f64, c: f64) -> Vec<f64> {
    if a.abs() < 1e-300 {
        if b.abs() < 1e-300 {
            return Vec::new();
        }
        return vec![-c / b];
    }
    let disc = b * b - 4.0 * a * c;
    if disc < 0.0 {
        return Vec::new();
    }
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    let mut r = vec![q / a];
    if q != 0.0 {
        r.push(c / q);
    }
    r
}

#[inline]
fn hermite1(p0: f64, d0: f64, p1: f64, d1: f64, s: f64) -> f64 {
    let s2 = s * s;
    let s3 = s2 * s;
    (2.0 * s3 - 3.0 * s2 + 1.0) * p0
        + (s3 - 2.0 * s2 + s) * d0
        + (-2.0 * s3 + 3.0 * s2) * p1
        + (s3 - s2) * d1
}

/// Cubic Hermite interpolant of a step at fraction `s`.
#[inline]
fn hermite(
    n: usize,
    ya: &StateVec,
    fa: &StateVec,
    yb: &StateVec,
    fb: &StateVec,
    len: f64,
    s: f64,
) -> StateVec {
    let mut y = [0.0; MAX_STATES];
    for i in 0..n {
        y[i] = hermite1(ya[i], len * fa[i], yb[i], len * fb[i], s);
    }
    y
}

/// Why a flow failed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum FlowError {
    /// Non-finite state or `|tb| > pi/2`, `|hb| > 100` at time `t` (s).
    Diverged(f64),
    /// No section crossing before `max_time`.
    NoCrossing,
}

/// The end of a flow.
#[derive(Debug, Clone, Copy)]
pub(crate) struct FlowEnd {
    /// Final state.
    pub y: StateVec,
    /// Final mode (updated at the final instant).
    pub mode: AnyMode,
    /// Time reached (s).
    pub time: f64,
    /// Located discrete switches.
    pub events: usize,
    /// Extremes of the structural displacements.
    pub track: Track,
}

/// Divergence limits (as the simulation's).
const MAX_PITCH: f64 = std::f64::consts::FRAC_PI_2;
const MAX_PLUNGE: f64 = 100.0;

#[inline]
fn full_rhs(sys: &Sys, y: &StateVec, mode: &AnyMode, f: &mut StateVec) -> crate::system::Eval {
    sys.rhs(y, mode, Branch::AsWritten, f)
}

fn stiff(sys: &Sys, mode: &AnyMode) -> StateVec {
    let mut l = [0.0; MAX_STATES];
    sys.stiff_diagonal(mode, &mut l);
    l
}

/// The mode at the end of a (sub)step of length `len` that started in `mode`, evaluated at
/// state `y` (its derivative is computed with the advanced mode).
fn updated(sys: &Sys, y: &StateVec, mode: &AnyMode, len: f64) -> AnyMode {
    let mut f = [0.0; MAX_STATES];
    let ev = full_rhs(sys, y, &sys.aero.advance(mode, len), &mut f);
    let mut m = *mode;
    sys.aero.update_mode(&y[N_STRUCT..], &ev.input, &mut m, len);
    m
}

/// Integrate the hybrid system from `(y0, mode0)` until `stop`, placing the discrete switches
/// of the flow logic inside the steps (module documentation).
pub(crate) fn flow(
    sys: &Sys,
    y0: &StateVec,
    mode0: &AnyMode,
    stop: Stop,
) -> Result<FlowEnd, FlowError> {
    let n = sys.n_states();
    let (h, nsteps, section) = match stop {
        Stop::Time { period, steps } => (period / steps.max(1) as f64, steps.max(1), None),
        Stop::Section {
            h,
            pitch,
            min_time,
            max_time,
        } => (h, (max_time / h).ceil() as usize, Some((pitch, min_time))),
    };
    let alpha10 = static_alpha1(sys);
    let mut y = *y0;
    let mut mode = *mode0;
    let mut main = Stepper::new(sys, h, Scheme::Etdrk4, &mode);
    let mut l = stiff(sys, &mode);
    let mut f = [0.0; MAX_STATES];
    full_rhs(sys, &y, &mode, &mut f);
    let mut track = Track::new(sys, &y);
    let mut events = 0usize;
    for k in 0..nsteps {
        let t = k as f64 * h;
        let mut n1 = [0.0; MAX_STATES];
        for i in 0..n {
            n1[i] = f[i] - l[i] * y[i];
        }
        let y_old = main.step(&y, &n1, &mode);
        if !y_old[..n].iter().all(|v| v.is_finite())
            || y_old[1].abs() > MAX_PITCH
            || y_old[0].abs() > MAX_PLUNGE
        {
            return Err(FlowError::Diverged(t));
        }
        let madv = sys.aero.advance(&mode, h);
        let mut f_old = [0.0; MAX_STATES];
        let ev = full_rhs(sys, &y_old, &madv, &mut f_old);
        let mut mnew = mode;
        let changed = sys
            .aero
            .update_mode(&y_old[N_STRUCT..], &ev.input, &mut mnew, h);
        let sig0 = signature(alpha10, &mode);
        if sig0.is_none() || signature(alpha10, &mnew) == sig0 {
            if let Some(end) = crossing(
                sys, section, t, &y, &f, &n1, &y_old, &f_old, &mode, h, &mut track, events,
            ) {
                return Ok(end);
            }
            track.segment(&y, &f, &y_old, &f_old, h);
            track.point(sys, &y_old);
            y = y_old;
            f = f_old;
            mode = mnew;
            if changed {
                main.set_mode(&mode);
                l = stiff(sys, &mode);
                full_rhs(sys, &y, &mode, &mut f);
            }
            continue;
        }
        // A switch inside the step, at the fraction `s` located on the Hermite interpolant.
        let (s, m_ev) = bisect_mode(|s| {
            let ys = hermite(n, &y, &f, &y_old, &f_old, h, s);
            let m = updated(sys, &ys, &mode, s * h);
            (signature(alpha10, &m) != sig0, m)
        });
        let m_ev = m_ev.unwrap_or(mnew);
        // Split the step at the switch: the old mode up to it, the new one after it. (A
        // second switch inside the same step is taken at the step's end, as in the
        // simulation.)
        let len = s * h;
        let ye = Stepper::new(sys, len, Scheme::Etdrk4, &mode).step(&y, &n1, &mode);
        let l_new = stiff(sys, &m_ev);
        let mut fe = [0.0; MAX_STATES];
        full_rhs(sys, &ye, &m_ev, &mut fe);
        let mut n1e = [0.0; MAX_STATES];
        for i in 0..n {
            n1e[i] = fe[i] - l_new[i] * ye[i];
        }
        let y1 = if h - len > 1e-14 * h {
            Stepper::new(sys, h - len, Scheme::Etdrk4, &m_ev).step(&ye, &n1e, &m_ev)
        } else {
            ye
        };
        if !y1[..n].iter().all(|v| v.is_finite())
            || y1[1].abs() > MAX_PITCH
            || y1[0].abs() > MAX_PLUNGE
        {
            return Err(FlowError::Diverged(t));
        }
        let rest = h - len;
        let mut f1 = [0.0; MAX_STATES];
        let ev1 = full_rhs(sys, &y1, &sys.aero.advance(&m_ev, rest), &mut f1);
        let mut m_end = m_ev;
        sys.aero
            .update_mode(&y1[N_STRUCT..], &ev1.input, &mut m_end, rest);
        if let Some(end) = crossing(
            sys, section, t, &y, &f, &n1, &y1, &f1, &mode, h, &mut track, events,
        ) {
            return Ok(end);
        }
        track.segment(&y, &f, &y1, &f1, h);
        track.point(sys, &y1);
        y = y1;
        mode = m_end;
        main.set_mode(&mode);
        l = stiff(sys, &mode);
        full_rhs(sys, &y, &mode, &mut f);
        events += 1;
    }
    if section.is_some() {
        return Err(FlowError::NoCrossing);
    }
    Ok(FlowEnd {
        y,
        mode,
        time: nsteps as f64 * h,
        events,
        track,
    })
}

/// If the piece from `(ya, fa)` to `(yb, fb)` (length `len`, started at time `t` in `mode`,
/// nonlinear part `n1` at its start) crosses the section upward, the state at the crossing.
#[allow(clippy::too_many_arguments)]
fn crossing(
    sys: &Sys,
    section: Option<(f64, f64)>,
    t: f64,
    ya: &StateVec,
    fa: &StateVec,
    n1: &StateVec,
    yb: &StateVec,
    fb: &StateVec,
    mode: &AnyMode,
    len: f64,
    track: &mut Track,
    events: usize,
) -> Option<FlowEnd> {
    let (c, tmin) = section?;
    if !(ya[1] < c && yb[1] >= c && t + len >= tmin) {
        return None;
    }
    let (s, _) = bisect(|s| hermite1(ya[1], len * fa[1], yb[1], len * fb[1], s) >= c);
    let lc = s * len;
    let stc = Stepper::new(sys, lc, Scheme::Etdrk4, mode);
    let yc = stc.step(ya, n1, mode);
    let mc = updated(sys, &yc, mode, lc);
    let mut fc = [0.0; MAX_STATES];
    full_rhs(sys, &yc, &sys.aero.advance(mode, lc), &mut fc);
    track.segment(ya, fa, &yc, &fc, lc);
    track.point(sys, &yc);
    Some(FlowEnd {
        y: yc,
        mode: mc,
        time: t + lc,
        events,
        track: *track,
    })
}

/// Smallest `s` in (0, 1] with `test(s)` true, assuming `test(0)` false and `test(1)` true.
fn bisect(mut test: impl FnMut(f64) -> bool) -> (f64, ()) {
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..BISECT_ITERS {
        if hi - lo < BISECT_TOL {
            break;
        }
        let mid = 0.5 * (lo + hi);
        if test(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    (hi, ())
}

/// [`bisect`] returning the mode found at the upper end.
fn bisect_mode(mut test: impl FnMut(f64) -> (bool, AnyMode)) -> (f64, Option<AnyMode>) {
    let (mut lo, mut hi) = (0.0, 1.0);
    let mut m_hi = None;
    for _ in 0..BISECT_ITERS {
        if hi - lo < BISECT_TOL {
            break;
        }
        let mid = 0.5 * (lo + hi);
        let (sw, m) = test(mid);
        if sw {
            hi = mid;
            m_hi = Some(m);
        } else {
            lo = mid;
        }
    }
    (hi, m_hi)
}
