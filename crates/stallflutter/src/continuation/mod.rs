//! Numerical continuation of limit-cycle oscillations (periodic orbits) with Floquet stability:
//! the branches a brute-force sweep cannot see (unstable LCOs), folds of cycles, the type of
//! each Hopf bifurcation, and the non-smooth events of the Beddoes–Leishman logic.
//!
//! **Method** (details and measured accuracy in `docs/continuation.md`):
//!
//! * *Equilibrium branch.* The static equilibrium on a grid of airspeeds with its critical
//!   eigenvalues; Hopf points are sign changes of the largest real part among complex pairs,
//!   refined by Brent's method (module `hopf`).
//! * *Periodic orbits.* Single shooting on the full coupled state (structure and aerodynamic
//!   lag states): the state at a Poincaré section (upward crossing of the structural pitch
//!   through a fixed value), the period and the airspeed are the unknowns; periodicity, the
//!   phase condition and one continuation equation are solved by Newton with Broyden updates
//!   of a finite-difference Jacobian of the flow map (module `shooting`). The BL flow phase and
//!   `tau_v` are the hybrid part of the state, carried from the end of one period to the start
//!   of the next; the flow map locates every discrete switch inside the time step
//!   (module `flow`), which makes it piecewise smooth, so the finite-difference monodromy matrix
//!   over the whole period contains the saltation terms of the switches.
//! * *Continuation.* Pseudo-arclength in the airspeed with step control (module `branch`), from a
//!   Hopf point (two small orbits at prescribed amplitudes, which also classify the Hopf point
//!   by the side on which the cycle emerges) or from a settled simulated LCO.
//! * *Stability.* Floquet multipliers = eigenvalues of the monodromy matrix; the multiplier at
//!   +1 (the phase direction) measures the accuracy; an orbit is stable when all others lie
//!   inside the unit circle. Folds (turning points in the airspeed), period doubling (a real
//!   multiplier through -1), Neimark–Sacker (a complex pair through the unit circle), branch
//!   points (a real multiplier through +1 without a turn) and grazing (a change in the number
//!   of switches per period) are detected between points and located by bisection.
//!
//! ```
//! use stallflutter::{Case, Model};
//!
//! let model = Model::new(&Case::dos_santos_2017())?;
//! let mut opt = model.continuation_options(13.0, 14.0);
//! opt.max_points = 12;
//! let c = model.continuation(&opt)?;
//! let h = &c.hopf[0];
//! assert!((h.speed_m_s - 13.3576).abs() < 1e-3 && h.kind == "supercritical");
//! let first = &c.segments[0].points[0];
//! assert!(first.stable && first.pitch_amplitude_deg > 0.0);
//! println!("{}", c.onset().sentence);
//! # Ok::<(), stallflutter::Error>(())
//! ```

mod branch;
mod flow;
mod hopf;
mod onset;
mod shooting;
#[cfg(test)]
mod tests;

use crate::aero::{AeroModel, AnyMode};
use crate::case::AeroKind;
use crate::system::{StateVec, MAX_STATES, N_STRUCT};
use crate::{Error, Model, Result};
use branch::{at_speed, changes, locate, make_point, step_from, Change, Point};
use flow::{flow, static_alpha1, FlowError, Stop};
use nalgebra::DVector;
pub use onset::Onset;
use serde::Serialize;
use shooting::{Shooting, SolveError};
use std::cell::Cell;

/// Where periodic branches start.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum Start {
    /// From every Hopf point in the range; then, if the settled simulation at the upper end
    /// of the range oscillates on a cycle no branch has found, from that cycle too.
    Auto,
    /// Only from the Hopf points in the range.
    Hopf,
    /// Only from the cycle settled by a simulation at this airspeed (m/s), continued both ways.
    Simulation {
        /// Airspeed of the simulation (m/s).
        speed_m_s: f64,
    },
}

/// Options of a continuation ([`Model::continuation_options`] fills them from the case).
#[derive(Debug, Clone, PartialEq)]
pub struct ContinuationOptions {
    /// Lower end of the airspeed range (m/s).
    pub speed_min_m_s: f64,
    /// Upper end of the airspeed range (m/s).
    pub speed_max_m_s: f64,
    /// Preset angle (deg).
    pub preset_deg: f64,
    /// Where branches start.
    pub start: Start,
    /// Largest number of orbit points over all branches (work limit), at most 100 000.
    pub max_points: usize,
    /// Largest number of one-period flow maps over the whole run (work limit).
    pub max_flow_maps: usize,
    /// Target time step (s): the period is divided into `round(T / dt)` equal steps.
    pub dt_s: f64,
    /// First arclength step (scaled units, see `docs/continuation.md`).
    pub initial_step: f64,
    /// Smallest arclength step: below it a branch stops (`not-converged`).
    pub min_step: f64,
    /// Largest arclength step.
    pub max_step: f64,
    /// Pitch amplitude (deg) of the first orbit from a Hopf point (the second has twice it).
    pub hopf_amplitude_deg: f64,
    /// Number of airspeeds of the equilibrium branch (>= 2).
    pub equilibrium_points: usize,
    /// Simulated time (s) of a start from simulation.
    pub settle_duration_s: f64,
    /// Newton iteration cap per point.
    pub max_newton_iterations: usize,
    /// Newton tolerance on the scaled residual.
    pub tolerance: f64,
    /// Airspeeds (m/s) the branches land on exactly when they pass them (e.g. to compare
    /// amplitudes with simulations at given airspeeds); empty by default.
    pub probe_speeds_m_s: Vec<f64>,
}

/// One point of the equilibrium branch.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EquilibriumPoint {
    /// Airspeed (m/s).
    pub speed_m_s: f64,
    /// Reduced velocity `U / (b w_t)`.
    pub reduced_velocity: f64,
    /// Structural pitch at the equilibrium (deg).
    pub pitch_deg: f64,
    /// Largest real part among complex pairs (1/s).
    pub growth_rate_per_s: Option<f64>,
    /// Frequency of that pair (Hz).
    pub critical_frequency_hz: Option<f64>,
    /// Largest real eigenvalue (1/s).
    pub leading_real_eigenvalue_per_s: Option<f64>,
    /// All eigenvalues with negative real parts.
    pub stable: bool,
}

/// A Hopf point with its classification.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HopfPoint {
    /// Airspeed (m/s).
    pub speed_m_s: f64,
    /// Reduced velocity `U / (b w_t)`.
    pub reduced_velocity: f64,
    /// Frequency of the critical pair (Hz).
    pub frequency_hz: f64,
    /// `supercritical` (the emerging cycle is stable: it lies on the side where the
    /// equilibrium is unstable), `subcritical` (it is unstable, on the stable side),
    /// `degenerate` (no measurable amplitude dependence) or `undetermined` (the small cycles
    /// did not converge).
    pub kind: &'static str,
    /// `+1` if the equilibrium loses stability with increasing airspeed, `-1` if it regains it.
    pub direction: f64,
    /// The amplitude test: `[pitch amplitude (deg), airspeed (m/s)]` of the two small cycles.
    pub amplitude_test: Vec<[f64; 2]>,
    /// Exponent `p` of `U - U_H ~ A^p` from the two cycles (2 at a smooth Hopf point).
    pub amplitude_exponent: Option<f64>,
    /// Width of the final Brent bracket (m/s).
    pub bracket_m_s: f64,
    /// Non-smooth features of the model at the equilibrium.
    pub nonsmooth: Vec<String>,
    /// Remarks on the classification (empty if the two tests agree).
    pub note: String,
}

/// One point of a periodic branch.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OrbitPoint {
    /// Airspeed (m/s).
    pub speed_m_s: f64,
    /// Reduced velocity `U / (b w_t)`.
    pub reduced_velocity: f64,
    /// Period (s).
    pub period_s: f64,
    /// Pitch amplitude, half the peak-to-peak of the structural pitch (deg).
    pub pitch_amplitude_deg: f64,
    /// Plunge amplitude, half the peak-to-peak (mm).
    pub plunge_amplitude_mm: f64,
    /// Centre of the pitch range, `(max + min)/2` (deg).
    pub pitch_centre_deg: f64,
    /// Largest modulus of the non-trivial Floquet multipliers.
    pub max_floquet_modulus: f64,
    /// All non-trivial multipliers inside the unit circle.
    pub stable: bool,
    /// The Floquet multipliers `[re, im]`, by decreasing modulus (the trivial one included).
    pub multipliers: Vec<[f64; 2]>,
    /// `|mu_trivial - 1|`, the accuracy check of the monodromy matrix.
    pub trivial_multiplier_error: f64,
    /// Newton iterations of the corrector.
    pub newton_iterations: usize,
    /// Located switches of the flow logic per period.
    pub switches_per_period: usize,
    /// Range of the angle of attack over the cycle `[min, max]` (deg, at the time steps).
    pub alpha_range_deg: [f64; 2],
    /// Largest `|Cn'|` over the cycle (Beddoes–Leishman; vortex shedding starts at `Cn1`);
    /// 0 for the other models.
    pub cn_prime_max: f64,
}

/// Why a branch ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum StopReason {
    /// It reached an end of the airspeed range (the last point is on it).
    RangeEnd,
    /// The cycle shrank back onto the equilibrium (another Hopf point).
    Equilibrium,
    /// The period grew beyond 20 times the first one (approach to a homoclinic orbit).
    PeriodLimit,
    /// The orbit diverges (`|pitch| > 90 deg`).
    Diverged,
    /// The corrector failed at the smallest step.
    NotConverged,
    /// The point or flow-map budget is spent.
    WorkLimit,
}

impl StopReason {
    /// Kebab-case name.
    pub fn as_str(self) -> &'static str {
        match self {
            StopReason::RangeEnd => "range-end",
            StopReason::Equilibrium => "equilibrium",
            StopReason::PeriodLimit => "period-limit",
            StopReason::Diverged => "diverged",
            StopReason::NotConverged => "not-converged",
            StopReason::WorkLimit => "work-limit",
        }
    }
}

/// A continued branch of periodic orbits.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Segment {
    /// `hopf` or `simulation`.
    pub start: &'static str,
    /// Airspeed of the start (m/s).
    pub start_speed_m_s: f64,
    /// Points in continuation order.
    pub points: Vec<OrbitPoint>,
    /// Why the branch ended.
    pub stop: StopReason,
    /// Detail of the stop.
    pub stop_note: String,
}

/// A fold (turning point) of a periodic branch.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fold {
    /// Airspeed (m/s).
    pub speed_m_s: f64,
    /// Reduced velocity `U / (b w_t)`.
    pub reduced_velocity: f64,
    /// Pitch amplitude of the cycle at the fold (deg).
    pub pitch_amplitude_deg: f64,
    /// Plunge amplitude of the cycle at the fold (mm).
    pub plunge_amplitude_mm: f64,
    /// Index of the segment.
    pub segment: usize,
    /// A real multiplier passes continuously through +1 (smooth fold); false where the
    /// turn is at a kink of the model.
    pub smooth: bool,
    /// Which kink of the model the cycle reaches at a non-smooth fold (empty if smooth).
    pub note: String,
}

/// A bifurcation other than a Hopf point or a fold.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OtherBifurcation {
    /// `period-doubling`, `neimark-sacker`, `branch-point` (a multiplier crosses the unit
    /// circle continuously at -1, as a complex pair, at +1 without a fold), `stability-jump`
    /// (it jumps across at a switch of the model), `grazing` (the number of switches of the
    /// flow logic per period changes: the orbit touches a switching surface) or `divergence`
    /// (a real eigenvalue of the equilibrium through zero).
    pub kind: &'static str,
    /// Airspeed (m/s).
    pub speed_m_s: f64,
    /// Reduced velocity `U / (b w_t)`.
    pub reduced_velocity: f64,
    /// Pitch amplitude of the cycle there (deg; 0 on the equilibrium branch).
    pub pitch_amplitude_deg: f64,
    /// Plunge amplitude of the cycle there (mm; 0 on the equilibrium branch).
    pub plunge_amplitude_mm: f64,
    /// Index of the segment (`None` for the equilibrium branch).
    pub segment: Option<usize>,
    /// What changed.
    pub note: String,
}

/// Work done.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContinuationStats {
    /// One-period flow maps computed.
    pub flow_maps: usize,
    /// Orbit points computed (all segments, located points included).
    pub points: usize,
    /// Mean Newton iterations per branch point.
    pub newton_iterations_per_point: f64,
    /// Largest trivial-multiplier error over all points.
    pub max_trivial_multiplier_error: f64,
}

/// The full result of [`Model::continuation`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Continuation {
    /// Preset (deg).
    pub preset_deg: f64,
    /// Aerodynamic model.
    pub aero: &'static str,
    /// `b w_t` (m/s).
    pub b_omega_pitch_m_s: f64,
    /// Plunge length `L` (m) of the reported plunge `h = L hb`.
    pub plunge_length_m: f64,
    /// Airspeed range (m/s).
    pub range_m_s: [f64; 2],
    /// The equilibrium branch.
    pub equilibrium: Vec<EquilibriumPoint>,
    /// Hopf points.
    pub hopf: Vec<HopfPoint>,
    /// Periodic branches.
    pub segments: Vec<Segment>,
    /// Folds of cycles.
    pub folds: Vec<Fold>,
    /// Other bifurcations.
    pub other_bifurcations: Vec<OtherBifurcation>,
    /// Work.
    pub stats: ContinuationStats,
}

/// One Hopf point of [`ContinuationRecord`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HopfRecord {
    /// Airspeed (m/s).
    pub speed_m_s: f64,
    /// Reduced velocity `U / (b w_t)`.
    pub reduced_velocity: f64,
    /// Frequency (Hz).
    pub frequency_hz: f64,
    /// `supercritical`, `subcritical`, `degenerate` or `undetermined`.
    pub kind: &'static str,
}

/// One fold of [`ContinuationRecord`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FoldRecord {
    /// Airspeed (m/s).
    pub speed_m_s: f64,
    /// Reduced velocity `U / (b w_t)`.
    pub reduced_velocity: f64,
    /// Pitch amplitude at the fold (deg).
    pub pitch_amplitude_deg: f64,
}

/// One other bifurcation of [`ContinuationRecord`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OtherRecord {
    /// Kind (see [`OtherBifurcation::kind`]).
    pub kind: &'static str,
    /// Airspeed (m/s).
    pub speed_m_s: f64,
}

/// One branch point of [`ContinuationRecord`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BranchRecord {
    /// Airspeed (m/s).
    pub speed_m_s: f64,
    /// Reduced velocity `U / (b w_t)`.
    pub reduced_velocity: f64,
    /// Period (s).
    pub period_s: f64,
    /// Half the peak-to-peak structural pitch (deg).
    pub pitch_amplitude_deg: f64,
    /// Half the peak-to-peak plunge (mm).
    pub plunge_amplitude_mm: f64,
    /// Largest modulus of the non-trivial Floquet multipliers.
    pub max_floquet_modulus: f64,
    /// All non-trivial multipliers inside the unit circle.
    pub stable: bool,
}

/// The flat record of a continuation: the JSON of `stallflutter continue --json` and of
/// Python's `Case.continuation`. `branch` holds the points of all segments in continuation
/// order.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContinuationRecord {
    /// Hopf points.
    pub hopf: Vec<HopfRecord>,
    /// Folds of cycles.
    pub folds: Vec<FoldRecord>,
    /// Other bifurcations.
    pub other_bifurcations: Vec<OtherRecord>,
    /// Orbit points.
    pub branch: Vec<BranchRecord>,
}

/// Column names of `branch.csv` (`stallflutter continue --out`).
pub const BRANCH_COLUMNS: [&str; 16] = [
    "segment",
    "speed_m_s",
    "reduced_velocity",
    "period_s",
    "pitch_amplitude_deg",
    "plunge_amplitude_mm",
    "pitch_centre_deg",
    "max_floquet_modulus",
    "stable",
    "trivial_multiplier_error",
    "newton_iterations",
    "switches_per_period",
    "alpha_min_deg",
    "alpha_max_deg",
    "cn_prime_max",
    "multipliers",
];

impl Continuation {
    /// The flat record (`stallflutter continue --json`).
    pub fn record(&self) -> ContinuationRecord {
        ContinuationRecord {
            hopf: self
                .hopf
                .iter()
                .map(|h| HopfRecord {
                    speed_m_s: h.speed_m_s,
                    reduced_velocity: h.reduced_velocity,
                    frequency_hz: h.frequency_hz,
                    kind: h.kind,
                })
                .collect(),
            folds: self
                .folds
                .iter()
                .map(|f| FoldRecord {
                    speed_m_s: f.speed_m_s,
                    reduced_velocity: f.reduced_velocity,
                    pitch_amplitude_deg: f.pitch_amplitude_deg,
                })
                .collect(),
            other_bifurcations: self
                .other_bifurcations
                .iter()
                .map(|o| OtherRecord {
                    kind: o.kind,
                    speed_m_s: o.speed_m_s,
                })
                .collect(),
            branch: self
                .segments
                .iter()
                .flat_map(|s| s.points.iter())
                .map(|p| BranchRecord {
                    speed_m_s: p.speed_m_s,
                    reduced_velocity: p.reduced_velocity,
                    period_s: p.period_s,
                    pitch_amplitude_deg: p.pitch_amplitude_deg,
                    plunge_amplitude_mm: p.plunge_amplitude_mm,
                    max_floquet_modulus: p.max_floquet_modulus,
                    stable: p.stable,
                })
                .collect(),
        }
    }

    /// The rows of `branch.csv`, one per orbit point, with the columns [`BRANCH_COLUMNS`]
    /// (multipliers as `re+imj` separated by `;`).
    pub fn branch_rows(&self) -> Vec<Vec<String>> {
        let mut rows = Vec::new();
        for (k, s) in self.segments.iter().enumerate() {
            for p in &s.points {
                let mults: Vec<String> = p
                    .multipliers
                    .iter()
                    .map(|m| format!("{:.10e}{:+.10e}j", m[0], m[1]))
                    .collect();
                rows.push(vec![
                    k.to_string(),
                    format!("{:.10e}", p.speed_m_s),
                    format!("{:.10e}", p.reduced_velocity),
                    format!("{:.10e}", p.period_s),
                    format!("{:.10e}", p.pitch_amplitude_deg),
                    format!("{:.10e}", p.plunge_amplitude_mm),
                    format!("{:.10e}", p.pitch_centre_deg),
                    format!("{:.10e}", p.max_floquet_modulus),
                    p.stable.to_string(),
                    format!("{:.3e}", p.trivial_multiplier_error),
                    p.newton_iterations.to_string(),
                    p.switches_per_period.to_string(),
                    format!("{:.10e}", p.alpha_range_deg[0]),
                    format!("{:.10e}", p.alpha_range_deg[1]),
                    format!("{:.10e}", p.cn_prime_max),
                    mults.join(";"),
                ]);
            }
        }
        rows
    }

    /// The stable cycle of a segment at airspeed `u` (m/s): pitch amplitude (deg), linearly
    /// interpolated between the two branch points that bracket `u` on a stable stretch.
    pub fn stable_pitch_amplitude_at(&self, u: f64) -> Option<f64> {
        for s in &self.segments {
            for w in s.points.windows(2) {
                let (a, b) = (&w[0], &w[1]);
                let (lo, hi) = if a.speed_m_s <= b.speed_m_s {
                    (a, b)
                } else {
                    (b, a)
                };
                if a.stable && b.stable && lo.speed_m_s <= u && u <= hi.speed_m_s {
                    let d = hi.speed_m_s - lo.speed_m_s;
                    let f = if d > 0.0 { (u - lo.speed_m_s) / d } else { 0.0 };
                    return Some(
                        lo.pitch_amplitude_deg
                            + f * (hi.pitch_amplitude_deg - lo.pitch_amplitude_deg),
                    );
                }
            }
        }
        None
    }
}

impl ContinuationOptions {
    /// Check every option against its documented range (errors name the option).
    pub fn validate(&self) -> Result<()> {
        let (a, b) = (self.speed_min_m_s, self.speed_max_m_s);
        if !(a.is_finite() && b.is_finite() && a > 0.0 && b > a) {
            return Err(Error::invalid(
                "speeds",
                format!("need 0 < A < B, got {a}:{b} m/s"),
            ));
        }
        if !(self.preset_deg.is_finite() && self.preset_deg.abs() < 90.0) {
            return Err(Error::invalid(
                "preset",
                format!("must be within (-90, 90) deg, got {}", self.preset_deg),
            ));
        }
        if let Start::Simulation { speed_m_s } = self.start {
            if !(speed_m_s.is_finite() && speed_m_s >= a && speed_m_s <= b) {
                return Err(Error::invalid(
                    "start.speed_m_s",
                    format!("must lie in the range [{a}, {b}] m/s, got {speed_m_s}"),
                ));
            }
        }
        if self.max_points == 0 || self.max_points > 100_000 {
            return Err(Error::invalid(
                "max_points",
                format!("must be in 1..=100000, got {}", self.max_points),
            ));
        }
        if self.max_flow_maps < 100 || self.max_flow_maps > 100_000_000 {
            return Err(Error::invalid(
                "max_flow_maps",
                format!("must be in 100..=1e8, got {}", self.max_flow_maps),
            ));
        }
        if !(self.dt_s.is_finite() && self.dt_s > 0.0) {
            return Err(Error::invalid(
                "dt_s",
                format!("must be > 0 s, got {}", self.dt_s),
            ));
        }
        let st = [self.initial_step, self.min_step, self.max_step];
        if !(st.iter().all(|v| v.is_finite() && *v > 0.0)
            && self.min_step <= self.initial_step
            && self.initial_step <= self.max_step)
        {
            return Err(Error::invalid(
                "step",
                format!(
                    "need 0 < min_step <= initial_step <= max_step, got {} <= {} <= {}",
                    self.min_step, self.initial_step, self.max_step
                ),
            ));
        }
        if !(self.hopf_amplitude_deg.is_finite()
            && self.hopf_amplitude_deg > 0.0
            && self.hopf_amplitude_deg <= 5.0)
        {
            return Err(Error::invalid(
                "hopf_amplitude_deg",
                format!("must be in (0, 5] deg, got {}", self.hopf_amplitude_deg),
            ));
        }
        if self.equilibrium_points < 2 || self.equilibrium_points > 10_000 {
            return Err(Error::invalid(
                "equilibrium_points",
                format!("must be in 2..=10000, got {}", self.equilibrium_points),
            ));
        }
        if !(self.settle_duration_s.is_finite() && self.settle_duration_s > 0.0) {
            return Err(Error::invalid(
                "settle_duration_s",
                format!("must be > 0 s, got {}", self.settle_duration_s),
            ));
        }
        if self.settle_duration_s / self.dt_s > 1e8 {
            return Err(Error::invalid(
                "settle_duration_s",
                "more than 1e8 time steps requested",
            ));
        }
        if self.max_newton_iterations == 0 || self.max_newton_iterations > 1000 {
            return Err(Error::invalid(
                "max_newton_iterations",
                format!("must be in 1..=1000, got {}", self.max_newton_iterations),
            ));
        }
        if self.probe_speeds_m_s.len() > 10_000
            || self
                .probe_speeds_m_s
                .iter()
                .any(|p| !(p.is_finite() && *p > 0.0))
        {
            return Err(Error::invalid(
                "probe_speeds_m_s",
                "at most 10000 airspeeds, each finite and > 0",
            ));
        }
        if !(self.tolerance.is_finite() && self.tolerance >= 1e-14 && self.tolerance <= 1e-3) {
            return Err(Error::invalid(
                "tolerance",
                format!("must be in [1e-14, 1e-3], got {}", self.tolerance),
            ));
        }
        Ok(())
    }
}

/// Bookkeeping shared by the segments of one run.
struct Run<'m> {
    model: &'m Model,
    opt: &'m ContinuationOptions,
    flows: usize,
    points: usize,
    newton: usize,
    newton_points: usize,
    segments: Vec<Segment>,
    folds: Vec<Fold>,
    other: Vec<OtherBifurcation>,
}

/// Weights of the pseudo-arclength norm: structural states, period and airspeed.
fn weights(n: usize) -> DVector<f64> {
    let mut w = DVector::zeros(n + 2);
    for i in 0..N_STRUCT {
        w[i] = 1.0;
    }
    w[n] = 1.0;
    w[n + 1] = 1.0;
    w
}

impl Model {
    /// Continuation options for the airspeed range `[speed_min, speed_max]` (m/s) with the
    /// case's preset and time step and the documented defaults.
    pub fn continuation_options(&self, speed_min: f64, speed_max: f64) -> ContinuationOptions {
        ContinuationOptions {
            speed_min_m_s: speed_min,
            speed_max_m_s: speed_max,
            preset_deg: self.case().structure.preset_deg,
            start: Start::Auto,
            max_points: 400,
            max_flow_maps: 200_000,
            dt_s: self.case().simulation.dt_s,
            initial_step: 0.01,
            min_step: 1e-5,
            max_step: 0.05,
            hopf_amplitude_deg: 0.25,
            equilibrium_points: 41,
            settle_duration_s: self.case().simulation.duration_s,
            max_newton_iterations: 20,
            tolerance: 1e-10,
            probe_speeds_m_s: Vec::new(),
        }
    }

    /// Continuation of the equilibrium and periodic branches over the options' airspeed
    /// range: Hopf points and their type, branches of stable and unstable cycles with Floquet
    /// multipliers, folds and other bifurcations (module documentation, `docs/continuation.md`).
    ///
    /// Errors: invalid options or a model that shooting cannot handle (`theodorsen`, a
    /// frequency-domain model) are [`Error::Invalid`]; a failed equilibrium or Hopf location
    /// is [`Error::Numerical`]. A branch that cannot be continued further ends with a
    /// [`StopReason`], not an error.
    pub fn continuation(&self, opt: &ContinuationOptions) -> Result<Continuation> {
        opt.validate()?;
        #[allow(unreachable_patterns)]
        match self.aero_kind() {
            AeroKind::Bl | AeroKind::BlAttached | AeroKind::Wagner | AeroKind::QuasiSteady => {}
            AeroKind::Theodorsen => {
                return Err(Error::invalid(
                    "aero.model",
                    "`theodorsen` is a frequency-domain model: continuation needs a time-domain \
                     model (use `wagner`, its time-domain counterpart)",
                ))
            }
            other => {
                let why = if other.is_discrete_time() {
                    "is a discrete-time model (its states are updated once per time step, so \
                     its flow map is not a smooth function of the period)"
                } else {
                    "is not supported by the shooting method"
                };
                return Err(Error::invalid(
                    "aero.model",
                    format!(
                        "`{}` {why}: continuation needs a continuous-time model (bl, \
                         bl-attached, wagner or quasi-steady)",
                        other.as_str()
                    ),
                ));
            }
        }
        self.system(opt.speed_max_m_s, opt.preset_deg)?;
        self.system(opt.speed_min_m_s, opt.preset_deg)?;
        let (lo, hi) = (opt.speed_min_m_s, opt.speed_max_m_s);
        let preset = opt.preset_deg;
        let bw = self.b_omega_pitch();
        let m = opt.equilibrium_points;
        let speeds: Vec<f64> = (0..m)
            .map(|i| lo + (hi - lo) * i as f64 / (m - 1) as f64)
            .collect();
        let eq = hopf::branch(self, preset, &speeds)?;
        let mut run = Run {
            model: self,
            opt,
            flows: 0,
            points: 0,
            newton: 0,
            newton_points: 0,
            segments: Vec::new(),
            folds: Vec::new(),
            other: Vec::new(),
        };
        let mut hopfs = Vec::new();
        for w in eq.windows(2) {
            let (a, b) = (&w[0], &w[1]);
            if a.growth.is_finite() && b.growth.is_finite() && (a.growth < 0.0) != (b.growth < 0.0)
            {
                hopfs.push(hopf::locate(self, preset, a, b)?);
            }
            if a.leading_real.is_finite()
                && b.leading_real.is_finite()
                && (a.leading_real < 0.0) != (b.leading_real < 0.0)
            {
                let f = a.leading_real / (a.leading_real - b.leading_real);
                let u = a.speed + f * (b.speed - a.speed);
                run.other.push(OtherBifurcation {
                    kind: "divergence",
                    speed_m_s: u,
                    reduced_velocity: u / bw,
                    pitch_amplitude_deg: 0.0,
                    plunge_amplitude_mm: 0.0,
                    segment: None,
                    note:
                        "a real eigenvalue of the equilibrium crosses zero (linear interpolation \
                           on the equilibrium grid)"
                            .into(),
                });
            }
        }
        let mut hopf_out = Vec::new();
        let mut connected = vec![false; hopfs.len()];
        for (k, h) in hopfs.iter().enumerate() {
            let mut rec = HopfPoint {
                speed_m_s: h.speed,
                reduced_velocity: h.speed / bw,
                frequency_hz: h.omega / (2.0 * std::f64::consts::PI),
                kind: "undetermined",
                direction: h.direction,
                amplitude_test: Vec::new(),
                amplitude_exponent: None,
                bracket_m_s: h.bracket_m_s,
                nonsmooth: h.point.nonsmooth.clone(),
                note: String::new(),
            };
            let follow = !connected[k] && !matches!(opt.start, Start::Simulation { .. });
            if let Some(u_end) = run.start_at_hopf(h, &mut rec, follow) {
                // The branch closed onto the equilibrium near another Hopf point.
                if let Some((j, _)) = hopfs
                    .iter()
                    .enumerate()
                    .filter(|(j, _)| *j != k)
                    .map(|(j, o)| (j, (o.speed - u_end).abs()))
                    .filter(|(_, d)| *d <= 0.02 * (hi - lo))
                    .min_by(|a, b| a.1.total_cmp(&b.1))
                {
                    connected[j] = true;
                }
            }
            hopf_out.push(rec);
        }
        match opt.start {
            Start::Simulation { speed_m_s } => run.start_at_simulated_cycle(speed_m_s)?,
            Start::Auto => {
                let covered = run.segments.iter().any(|s| {
                    s.points
                        .iter()
                        .any(|p| p.stable && (p.speed_m_s - hi).abs() <= 1e-9 * hi)
                });
                let spent = run.points >= opt.max_points
                    || run.segments.iter().any(|s| s.stop == StopReason::WorkLimit);
                if !covered && !spent {
                    // Is there an attractor at the upper end that no branch has found?
                    run.start_at_new_simulated_cycle(hi)?;
                }
            }
            Start::Hopf => {}
        }
        let pts: Vec<&OrbitPoint> = run.segments.iter().flat_map(|s| s.points.iter()).collect();
        let stats = ContinuationStats {
            flow_maps: run.flows,
            points: run.points,
            newton_iterations_per_point: if run.newton_points > 0 {
                run.newton as f64 / run.newton_points as f64
            } else {
                0.0
            },
            max_trivial_multiplier_error: pts
                .iter()
                .map(|p| p.trivial_multiplier_error)
                .fold(0.0, f64::max),
        };
        Ok(Continuation {
            preset_deg: preset,
            aero: self.aero_kind().as_str(),
            b_omega_pitch_m_s: bw,
            plunge_length_m: self.plunge_length,
            range_m_s: [lo, hi],
            equilibrium: eq
                .iter()
                .map(|p| EquilibriumPoint {
                    speed_m_s: p.speed,
                    reduced_velocity: p.speed / bw,
                    pitch_deg: p.state[1].to_degrees(),
                    growth_rate_per_s: p.growth.is_finite().then_some(p.growth),
                    critical_frequency_hz: p
                        .growth
                        .is_finite()
                        .then_some(p.omega / (2.0 * std::f64::consts::PI)),
                    leading_real_eigenvalue_per_s: p
                        .leading_real
                        .is_finite()
                        .then_some(p.leading_real),
                    stable: p.growth < 0.0 && p.leading_real < 0.0,
                })
                .collect(),
            hopf: hopf_out,
            segments: run.segments,
            folds: run.folds,
            other_bifurcations: run.other,
            stats,
        })
    }
}

impl<'m> Run<'m> {
    fn shooting(
        &self,
        n: usize,
        period: f64,
        speed: f64,
        section: f64,
        scale: Vec<f64>,
        alpha10: f64,
    ) -> Shooting<'m> {
        let mut s = scale;
        s.push(period);
        s.push(speed);
        Shooting {
            model: self.model,
            preset_deg: self.opt.preset_deg,
            n,
            steps: Cell::new(((period / self.opt.dt_s).round() as usize).max(16)),
            scale: s,
            section: Cell::new(section),
            flows: Cell::new(0),
            max_flows: self.opt.max_flow_maps.saturating_sub(self.flows),
            fd_step: shooting::FD_STEP,
            central: false,
            alpha10,
        }
    }

    fn orbit_point(&self, sh: &Shooting<'_>, p: &Point) -> OrbitPoint {
        let (_, period, speed) = sh.unpack(&p.solved.z);
        let tr = p.track();
        let l_mm = self.model.plunge_length * 1e3;
        let maxm = p.max_modulus();
        OrbitPoint {
            speed_m_s: speed,
            reduced_velocity: speed / self.model.b_omega_pitch(),
            period_s: period,
            pitch_amplitude_deg: (0.5 * (tr.pitch[1] - tr.pitch[0])).to_degrees(),
            plunge_amplitude_mm: 0.5 * (tr.plunge[1] - tr.plunge[0]) * l_mm,
            pitch_centre_deg: (0.5 * (tr.pitch[1] + tr.pitch[0])).to_degrees(),
            max_floquet_modulus: maxm,
            stable: maxm < 1.0,
            multipliers: p.mults.iter().map(|m| [m.re, m.im]).collect(),
            trivial_multiplier_error: p.trivial_error(),
            newton_iterations: p.solved.iterations,
            switches_per_period: p.solved.end.events,
            alpha_range_deg: [tr.alpha[0].to_degrees(), tr.alpha[1].to_degrees()],
            cn_prime_max: tr.cn_prime,
        }
    }

    /// The two small cycles at a Hopf point (amplitude test, fills the classification) and,
    /// if `follow`, the branch continued from them. Returns the airspeed where the branch
    /// ended if it shrank back onto the equilibrium.
    fn start_at_hopf(&mut self, h: &hopf::Hopf, rec: &mut HopfPoint, follow: bool) -> Option<f64> {
        let model = self.model;
        let sys = model.system(h.speed, self.opt.preset_deg).ok()?;
        let n = sys.n_states();
        let period = 2.0 * std::f64::consts::PI / h.omega;
        let y_e = h.point.state;
        let sh = self.shooting(
            n,
            period,
            h.speed,
            y_e[1],
            Shooting::state_scales(&sys),
            static_alpha1(&sys),
        );
        let w = weights(n);
        let a1 = self.opt.hopf_amplitude_deg.to_radians();
        let mut first: Vec<Point> = Vec::new();
        for k in 0..2 {
            let amp = a1 * (1 + k) as f64;
            let mut y0 = y_e;
            for i in 0..n {
                y0[i] += amp * h.eigvec[i].re;
            }
            let mut z0 = sh.pack(&y0, period, h.speed);
            if let Some(p) = first.last() {
                // U - U_H ~ A^2: extrapolate the period and airspeed of the first cycle.
                z0[n] = p.solved.z[n];
                z0[n + 1] = 1.0 + 4.0 * (p.solved.z[n + 1] - 1.0);
            }
            let mut a = DVector::zeros(n + 2);
            a[3] = 1.0;
            let b = (y_e[3] + amp * h.omega) / sh.scale[3];
            let res = sh.solve(
                &z0,
                &h.point.mode,
                (&a, b),
                None,
                self.opt.max_newton_iterations,
                self.opt.tolerance,
            );
            let Ok(solved) = res else {
                break;
            };
            // Orientation: away from the Hopf point (growing pitch rate at the section).
            let orient = match first.last() {
                Some(p) => &solved.z - &p.solved.z,
                None => {
                    let mut d = DVector::zeros(n + 2);
                    d[3] = 1.0;
                    d
                }
            };
            let Ok(p) = make_point(&sh, solved, &w, &orient) else {
                break;
            };
            first.push(p);
        }
        if first.len() < 2 {
            self.flows += sh.flows.get();
            rec.kind = "undetermined";
            return None;
        }
        let d1 = first[0].speed(&sh) - h.speed;
        let d2 = first[1].speed(&sh) - h.speed;
        let amps: Vec<f64> = first.iter().map(|p| p.pitch_amplitude()).collect();
        rec.amplitude_test = first
            .iter()
            .map(|p| [p.pitch_amplitude().to_degrees(), p.speed(&sh)])
            .collect();
        rec.amplitude_exponent = if d1 * d2 > 0.0 && amps[1] > amps[0] {
            Some((d2 / d1).ln() / (amps[1] / amps[0]).ln())
        } else {
            None
        };
        // Supercritical: the emerging cycle is stable (it then lies on the side where the
        // equilibrium is unstable). Where the equilibrium sits on a kink of the model the
        // cycles need not emerge at the eigenvalue crossing; the side test is then reported.
        let stable = first[0].max_modulus() < 1.0;
        let side_super = d1.signum() == h.direction;
        rec.kind = if d1.abs() < 1e-9 * h.speed {
            "degenerate"
        } else if stable {
            "supercritical"
        } else {
            "subcritical"
        };
        if d1.abs() >= 1e-9 * h.speed && stable != side_super {
            rec.note = format!(
                "non-smooth Hopf point: the small cycles emerge at {:.6} m/s ({}), on the side \
                 where the eigenvalues of the equilibrium say it is {} (the equilibrium sits on \
                 a kink of the model)",
                first[0].speed(&sh),
                if stable { "stable" } else { "unstable" },
                if side_super { "unstable" } else { "stable" }
            );
        }
        if !follow {
            self.flows += sh.flows.get();
            return None;
        }
        let last = first.pop()?;
        let first_pt = first.pop()?;
        self.count_newton(&first_pt);
        let a = self.orbit_point(&sh, &first_pt);
        let seg = self.segment(sh, "hopf", h.speed, vec![a], last);
        let end = (seg.stop == StopReason::Equilibrium)
            .then(|| seg.points.last().map(|p| p.speed_m_s))
            .flatten();
        self.segments.push(seg);
        end
    }

    /// Which non-smooth feature of the model a cycle touches: the vortex-onset condition
    /// `|Cn'| = Cn1` or the Kirchhoff break `|alpha| = alpha_1` (within 2 %).
    fn kink_at(&self, p: &OrbitPoint) -> String {
        let bl = &self.model.case().aero.beddoes_leishman;
        let full = self.model.aero_kind() == AeroKind::Bl;
        let amax = p.alpha_range_deg[0].abs().max(p.alpha_range_deg[1].abs());
        if full && (p.cn_prime_max - bl.cn1).abs() <= 0.02 * bl.cn1 {
            format!(
                "the cycle reaches the vortex-onset condition |Cn'| = Cn1 = {} (grazing of the \
                 switching surface; largest |Cn'| {:.4})",
                bl.cn1, p.cn_prime_max
            )
        } else if full && (amax - bl.alpha1_deg).abs() <= 0.02 * bl.alpha1_deg {
            format!(
                "the cycle reaches the break of the Kirchhoff law |alpha| = alpha_1 = {} deg \
                 (largest |alpha| {amax:.3} deg)",
                bl.alpha1_deg
            )
        } else {
            "the multipliers jump across +1 (a kink of the model)".to_string()
        }
    }

    fn count_newton(&mut self, p: &Point) {
        self.newton += p.solved.iterations;
        self.newton_points += 1;
    }

    /// Continue from the simulated cycle at `u` only if no branch passes there with the same
    /// amplitude.
    fn start_at_new_simulated_cycle(&mut self, u: f64) -> Result<()> {
        let Some((y, mode, period, c, amp)) = self.settle(u)? else {
            return Ok(());
        };
        let known = self.segments.iter().any(|s| {
            s.points.iter().any(|p| {
                p.stable
                    && (p.speed_m_s - u).abs() <= 0.02 * u
                    && (p.pitch_amplitude_deg - amp.to_degrees()).abs()
                        <= 0.05 * p.pitch_amplitude_deg.max(amp.to_degrees())
            })
        });
        if known {
            return Ok(());
        }
        self.continue_from_state(u, y, mode, period, c);
        Ok(())
    }

    fn start_at_simulated_cycle(&mut self, u: f64) -> Result<()> {
        match self.settle(u)? {
            Some((y, mode, period, c, _)) => {
                self.continue_from_state(u, y, mode, period, c);
                Ok(())
            }
            None => Err(Error::invalid(
                "start.speed_m_s",
                format!(
                    "the simulation at {u} m/s does not settle on a cycle (it decays or \
                     diverges): no cycle to start from"
                ),
            )),
        }
    }

    /// Settle a simulation at `u` and return the state at an upward section crossing, its
    /// mode, the period estimate, the section and the pitch amplitude (rad); `None` if the
    /// response decays.
    #[allow(clippy::type_complexity)]
    fn settle(&mut self, u: f64) -> Result<Option<(StateVec, AnyMode, f64, f64, f64)>> {
        let model = self.model;
        let sys = model.system(u, self.opt.preset_deg)?;
        let i = model.sim_options().initial;
        let (mut y, mut mode) = sys.initial_state(i.hb, i.tb, i.hbd, i.tbd);
        {
            let mut f = [0.0; MAX_STATES];
            let ev = sys.rhs(&y, &mode, crate::aero::Branch::AsWritten, &mut f);
            sys.aero
                .update_mode(&y[N_STRUCT..], &ev.input, &mut mode, 0.0);
        }
        let dt = self.opt.dt_s;
        let total = self.opt.settle_duration_s;
        let run = |y: &StateVec, mode: &AnyMode, dur: f64| {
            flow(
                &sys,
                y,
                mode,
                Stop::Time {
                    period: dur,
                    steps: ((dur / dt).round() as usize).max(1),
                },
            )
        };
        let a = match run(&y, &mode, 0.8 * total) {
            Ok(e) => e,
            Err(_) => return Ok(None),
        };
        let b = match run(&a.y, &a.mode, 0.2 * total) {
            Ok(e) => e,
            Err(_) => return Ok(None),
        };
        let amp = 0.5 * (b.track.pitch[1] - b.track.pitch[0]);
        if amp < 1e-3f64.to_radians() {
            return Ok(None);
        }
        let c = 0.5 * (b.track.pitch[1] + b.track.pitch[0]);
        y = b.y;
        mode = b.mode;
        let cross = |y: &StateVec, mode: &AnyMode, tmin: f64| {
            flow(
                &sys,
                y,
                mode,
                Stop::Section {
                    h: dt,
                    pitch: c,
                    min_time: tmin,
                    max_time: total.max(100.0 * dt),
                },
            )
        };
        let s0 = match cross(&y, &mode, 0.0) {
            Ok(e) => e,
            Err(FlowError::NoCrossing) | Err(FlowError::Diverged(_)) => return Ok(None),
        };
        // Period: the first return to the section that closes the orbit (up to 4 crossings).
        let mut ys = s0.y;
        let mut ms = s0.mode;
        let mut t = 0.0;
        let scale = amp.max(1e-6);
        for _ in 0..4 {
            let s1 = match cross(&ys, &ms, 4.0 * dt) {
                Ok(e) => e,
                Err(_) => return Ok(None),
            };
            t += s1.time;
            ys = s1.y;
            ms = s1.mode;
            let d = (0..N_STRUCT)
                .map(|k| {
                    let sc = if k >= 2 { sys.section.omega_pitch } else { 1.0 };
                    ((ys[k] - s0.y[k]) / sc).abs()
                })
                .fold(0.0, f64::max);
            if d < 0.02 * scale {
                return Ok(Some((s0.y, s0.mode, t, c, amp)));
            }
        }
        Ok(Some((s0.y, s0.mode, t, c, amp)))
    }

    /// Natural-parameter solve at `u` from a simulated state, then continuation both ways.
    fn continue_from_state(&mut self, u: f64, y: StateVec, mode: AnyMode, period: f64, c: f64) {
        let Ok(sys) = self.model.system(u, self.opt.preset_deg) else {
            return;
        };
        let n = sys.n_states();
        let w = weights(n);
        for dir in [-1.0, 1.0] {
            let sh = self.shooting(
                n,
                period,
                u,
                c,
                Shooting::state_scales(&sys),
                static_alpha1(&sys),
            );
            let z0 = sh.pack(&y, period, u);
            let mut a = DVector::zeros(n + 2);
            a[n + 1] = 1.0;
            let res = sh.solve(
                &z0,
                &mode,
                (&a, 1.0),
                None,
                self.opt.max_newton_iterations,
                self.opt.tolerance,
            );
            let mut orient = DVector::zeros(n + 2);
            orient[n + 1] = dir;
            let p = res.and_then(|s| make_point(&sh, s, &w, &orient));
            match p {
                Ok(p) => {
                    let seg = if dir < 0.0 {
                        self.segment(sh, "simulation", u, Vec::new(), p)
                    } else {
                        // The start point is already the first point of the other direction.
                        let mut s = self.segment(sh, "simulation", u, Vec::new(), p);
                        if !s.points.is_empty() {
                            s.points.remove(0);
                        }
                        s
                    };
                    self.segments.push(seg);
                }
                Err(e) => {
                    self.flows += sh.flows.get();
                    self.segments.push(Segment {
                        start: "simulation",
                        start_speed_m_s: u,
                        points: Vec::new(),
                        stop: match e {
                            SolveError::WorkLimit => StopReason::WorkLimit,
                            SolveError::Diverged => StopReason::Diverged,
                            _ => StopReason::NotConverged,
                        },
                        stop_note: format!("the simulated cycle at {u} m/s: {}", e.message()),
                    });
                    return;
                }
            }
        }
    }

    /// Continue from `p` (already solved, tangent oriented); `pre` are points before it.
    fn segment(
        &mut self,
        sh: Shooting<'_>,
        start: &'static str,
        start_speed: f64,
        pre: Vec<OrbitPoint>,
        p: Point,
    ) -> Segment {
        let opt = self.opt;
        let (lo, hi) = (opt.speed_min_m_s, opt.speed_max_m_s);
        let n = sh.n;
        let w = weights(n);
        let seg_index = self.segments.len();
        let mut points = pre;
        self.count_newton(&p);
        let op = self.orbit_point(&sh, &p);
        points.push(op);
        self.points += points.len();
        let t_first = p.period(&sh);
        let amp_min = 0.5 * opt.hopf_amplitude_deg.to_radians();
        let mut cur = p;
        let mut ds = opt.initial_step;
        let mut skip_probe = false;
        let mut crawl = 0usize;
        let (stop, note) = loop {
            if self.points >= opt.max_points {
                break (
                    StopReason::WorkLimit,
                    format!("{} points computed", opt.max_points),
                );
            }
            let n1 = n + 1;
            let zu = cur.solved.z[n1];
            let tu = cur.tangent[n1];
            let u_pred = (zu + ds * tu) * sh.scale[n1];
            let landing = if u_pred > hi && tu > 0.0 {
                Some(hi)
            } else if u_pred < lo && tu < 0.0 {
                Some(lo)
            } else {
                None
            };
            // A probe airspeed strictly between this point and the predictor: land on it.
            let u_cur = zu * sh.scale[n1];
            let probe = if skip_probe {
                None
            } else {
                opt.probe_speeds_m_s
                    .iter()
                    .copied()
                    .filter(|&p| {
                        (p - u_cur) * tu > 0.0
                            && (p - u_cur).abs() > 1e-9 * p.abs()
                            && (u_pred.clamp(lo, hi) - p) * tu >= 0.0
                    })
                    .min_by(|a, b| (a - u_cur).abs().total_cmp(&(b - u_cur).abs()))
            };
            skip_probe = false;
            let res = match (probe, landing) {
                (Some(up), _) => {
                    match at_speed(&sh, &cur, up, &w, opt.max_newton_iterations, opt.tolerance) {
                        Ok(q) => Ok(q),
                        Err(SolveError::WorkLimit) => Err(SolveError::WorkLimit),
                        Err(_) => {
                            // The branch may turn before reaching it: a normal step instead.
                            skip_probe = true;
                            continue;
                        }
                    }
                }
                (None, Some(ub)) => {
                    at_speed(&sh, &cur, ub, &w, opt.max_newton_iterations, opt.tolerance)
                }
                (None, None) => {
                    step_from(&sh, &cur, ds, &w, opt.max_newton_iterations, opt.tolerance)
                }
            };
            let landing = if probe.is_some() { None } else { landing };
            let q = match res {
                Ok(q) => q,
                Err(SolveError::WorkLimit) => {
                    break (StopReason::WorkLimit, "flow-map budget spent".into())
                }
                Err(SolveError::Fatal(s)) => break (StopReason::NotConverged, s),
                Err(e) => {
                    ds *= 0.5;
                    if ds < opt.min_step {
                        let reason = if matches!(e, SolveError::Diverged) {
                            StopReason::Diverged
                        } else {
                            StopReason::NotConverged
                        };
                        break (reason, e.message());
                    }
                    continue;
                }
            };
            let cosang = branch::tangent_cos(&cur, &q, &w);
            if landing.is_none() && probe.is_none() && cosang < 0.5 && ds > 16.0 * opt.min_step {
                ds *= 0.5;
                continue;
            }
            self.count_newton(&q);
            // Bifurcations between cur and q.
            let s_q = shooting::wdot(&cur.tangent, &(&q.solved.z - &cur.solved.z), &w);
            for ch in changes(&sh, &cur, &q) {
                let (pa, pb) = locate(
                    &sh,
                    ch,
                    &cur,
                    &q,
                    s_q,
                    &w,
                    opt.max_newton_iterations,
                    opt.tolerance,
                    10,
                );
                let oa = self.orbit_point(&sh, &pa);
                let ob = self.orbit_point(&sh, &pb);
                let u = 0.5 * (oa.speed_m_s + ob.speed_m_s);
                let bw = self.model.b_omega_pitch();
                match ch {
                    Change::Fold => {
                        // Smooth if a non-trivial real multiplier is near +1 on both sides.
                        let near1 = |p: &Point| {
                            p.mults.iter().enumerate().any(|(i, m)| {
                                i != p.triv && (m - nalgebra::Complex::new(1.0, 0.0)).norm() < 0.05
                            })
                        };
                        let smooth = near1(&pa) && near1(&pb);
                        let note = if smooth {
                            String::new()
                        } else {
                            self.kink_at(&oa)
                        };
                        self.folds.push(Fold {
                            speed_m_s: if tu > 0.0 {
                                oa.speed_m_s.max(ob.speed_m_s)
                            } else {
                                oa.speed_m_s.min(ob.speed_m_s)
                            },
                            reduced_velocity: u / bw,
                            pitch_amplitude_deg: 0.5
                                * (oa.pitch_amplitude_deg + ob.pitch_amplitude_deg),
                            plunge_amplitude_mm: 0.5
                                * (oa.plunge_amplitude_mm + ob.plunge_amplitude_mm),
                            segment: seg_index,
                            smooth,
                            note,
                        })
                    }
                    Change::Stability => {
                        // The multiplier that crosses: nearest the unit circle on either side.
                        let (ma, mb) = (pa.critical(), pb.critical());
                        let m = if (ma.norm() - 1.0).abs() < (mb.norm() - 1.0).abs() {
                            ma
                        } else {
                            mb
                        };
                        let gap = (ma.norm() - 1.0).abs().max((mb.norm() - 1.0).abs());
                        let real = m.im.abs() <= 1e-9 * (1.0 + m.norm());
                        let (kind, what) = if gap > 0.02 {
                            (
                                "stability-jump",
                                format!(
                                    "a multiplier jumps across the unit circle (modulus {:.4} -> \
                                     {:.4}) at a switch of the model",
                                    ma.norm(),
                                    mb.norm()
                                ),
                            )
                        } else if !real {
                            (
                                "neimark-sacker",
                                format!("the pair {m:.4} crosses the unit circle"),
                            )
                        } else if m.re < 0.0 {
                            (
                                "period-doubling",
                                format!("a real multiplier crosses -1 ({:.4})", m.re),
                            )
                        } else {
                            (
                                "branch-point",
                                format!(
                                    "a real multiplier crosses +1 without a fold ({:.4})",
                                    m.re
                                ),
                            )
                        };
                        self.other.push(OtherBifurcation {
                            kind,
                            speed_m_s: u,
                            reduced_velocity: u / bw,
                            pitch_amplitude_deg: 0.5
                                * (oa.pitch_amplitude_deg + ob.pitch_amplitude_deg),
                            plunge_amplitude_mm: 0.5
                                * (oa.plunge_amplitude_mm + ob.plunge_amplitude_mm),
                            segment: Some(seg_index),
                            note: what,
                        });
                    }
                    Change::Grazing => {
                        self.other.push(OtherBifurcation {
                            kind: "grazing",
                            speed_m_s: u,
                            reduced_velocity: u / bw,
                            pitch_amplitude_deg: 0.5
                                * (oa.pitch_amplitude_deg + ob.pitch_amplitude_deg),
                            plunge_amplitude_mm: 0.5
                                * (oa.plunge_amplitude_mm + ob.plunge_amplitude_mm),
                            segment: Some(seg_index),
                            note: format!(
                                "switches of the flow logic per period: {} -> {}",
                                pa.solved.end.events, pb.solved.end.events
                            ),
                        });
                    }
                }
            }
            let oq = self.orbit_point(&sh, &q);
            points.push(oq);
            self.points += 1;
            // Move the section to the centre of the pitch range if it drifted.
            let tr = q.track();
            let centre = 0.5 * (tr.pitch[0] + tr.pitch[1]);
            let amp = 0.5 * (tr.pitch[1] - tr.pitch[0]);
            let it = q.solved.iterations;
            let period = q.period(&sh);
            cur = q;
            if landing.is_some() {
                break (StopReason::RangeEnd, String::new());
            }
            if amp < amp_min {
                break (
                    StopReason::Equilibrium,
                    format!("the cycle shrank to {:.3e} deg", amp.to_degrees()),
                );
            }
            if period > 20.0 * t_first {
                break (StopReason::PeriodLimit, format!("period {period:.4} s"));
            }
            if (sh.section.get() - centre).abs() > 0.3 * amp {
                sh.section.set(centre);
                // The phase row is unchanged; the new section applies from the next solve.
            }
            let h_now = period / sh.steps.get() as f64;
            if (h_now - opt.dt_s).abs() > 0.3 * opt.dt_s {
                sh.steps.set(((period / opt.dt_s).round() as usize).max(16));
            }
            ds = if it <= 4 {
                (1.3 * ds).min(opt.max_step)
            } else if it >= 8 {
                (0.6 * ds).max(opt.min_step)
            } else {
                ds
            };
            // Stagnation: many points in a row at a step near the smallest (a region where
            // the flow map is too rough for the corrector).
            crawl = if ds < 16.0 * opt.min_step {
                crawl + 1
            } else {
                0
            };
            if crawl >= 40 {
                break (
                    StopReason::NotConverged,
                    format!(
                        "stagnation: 40 points in a row with an arclength step below {:.1e} near \
                         {:.4} m/s",
                        16.0 * opt.min_step,
                        cur.speed(&sh)
                    ),
                );
            }
        };
        self.flows += sh.flows.get();
        Segment {
            start,
            start_speed_m_s: start_speed,
            points,
            stop,
            stop_note: note,
        }
    }
}

/// A converged orbit at airspeed `u` from a settled simulation (for the internal accuracy
/// tests).
#[cfg(test)]
pub(crate) fn settled_orbit<'m>(
    model: &'m Model,
    opt: &'m ContinuationOptions,
    u: f64,
) -> (Shooting<'m>, Point) {
    let mut run = Run {
        model,
        opt,
        flows: 0,
        points: 0,
        newton: 0,
        newton_points: 0,
        segments: Vec::new(),
        folds: Vec::new(),
        other: Vec::new(),
    };
    let (y, mode, period, c, _) = run.settle(u).unwrap().expect("a cycle");
    let sys = model.system(u, opt.preset_deg).unwrap();
    let n = sys.n_states();
    let sh = run.shooting(
        n,
        period,
        u,
        c,
        Shooting::state_scales(&sys),
        static_alpha1(&sys),
    );
    let z0 = sh.pack(&y, period, u);
    let mut a = DVector::zeros(n + 2);
    a[n + 1] = 1.0;
    let s = sh
        .solve(&z0, &mode, (&a, 1.0), None, 30, opt.tolerance)
        .unwrap_or_else(|e| panic!("{}", e.message()));
    let w = weights(n);
    let mut orient = DVector::zeros(n + 2);
    orient[n + 1] = 1.0;
    let p = make_point(&sh, s, &w, &orient).unwrap_or_else(|e| panic!("{}", e.message()));
    (sh, p)
}
