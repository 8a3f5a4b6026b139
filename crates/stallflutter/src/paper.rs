//! The reproduction of dos Santos, Pereira & Marques (2017), its checks against the paper's
//! statements, and the readings study that settles the paper's ambiguous conventions.
//!
//! [`reproduce`] runs every analysis of the paper on one case with the full Beddoes–Leishman
//! model (`bl`) and its attached-flow part (`bl-attached`):
//!
//! * the linear flutter speed at zero preset (eigenvalues, Sec. 4: 13.71 m/s);
//! * bifurcation diagrams over 8–20 m/s for the paper's presets [`PAPER_PRESETS`] on the `up`,
//!   `down` and `fresh` branches (Figs. 8, 11–12), and `bl-attached` at 0° and 11.5° (Fig. 9);
//! * the onset of each preset and its type, smooth or jump ([`crate::sweep::classify_onset`]);
//! * the flutter onset against preset, 0–20° in 0.5° steps, by eigenvalues and by time
//!   simulation to 0.1 m/s (Fig. 16);
//! * with [`Settings::figure_data`]: Welch spectra at zero preset (Figs. 6–7), load loops and
//!   phase portraits (Figs. 13–14) and time histories (Fig. 5);
//! * the stall-event incidences of the `fresh` branch (Fig. 15);
//! * with [`Settings::continuation`]: the continuation of the periodic branches of every
//!   preset (stable and unstable LCOs, Hopf points, folds; [`crate::continuation`]), overlaid
//!   on Figs. 8, 9 and 11–12, and one sentence per preset on the kind of onset;
//! * 14 [`PaperCheck`]s: each statement of the paper, what it leads us to expect, what we
//!   measure, and whether the two agree (criteria in each check's `note`).
//!
//! [`readings`] repeats the checks for every combination of the readings A1 (2) × A2 (2) ×
//! A3 (4) × A8 (2) of `docs/model.md` (32 readings, in parallel) and ranks them
//! ([`ReadingsStudy::best`]: most agreeing statements, ties broken by the distance of the linear
//! flutter speed to the paper's 13.71 m/s).
//!
//! Everything is deterministic: the same case and settings give identical records for any
//! number of threads.

use crate::case::{AeroKind, Case, PlungeStiffness};
use crate::case::{Conventions, DampingScaling, PitchSpringReference, PlungeLength};
use crate::continuation::ContinuationRecord;
use crate::integrate::{SimOptions, Simulation};
use crate::response::welch;
use crate::stability::Flutter;
use crate::sweep::{
    classify_onset, onset_by_simulation, speed_range, BranchKind, OnsetType, SweepOptions,
    SweepPoint,
};
use crate::{budget, Error, Model, Result};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// The presets tested in the paper (deg).
pub const PAPER_PRESETS: [f64; 5] = [0.0, 11.5, 12.5, 17.5, 19.5];

/// The paper's linear flutter speed of its numerical model at zero preset (m/s, Sec. 4).
pub const PAPER_LINEAR_FLUTTER_SPEED_M_S: f64 = 13.71;

/// The measured flutter onset at zero preset (m/s, Sec. 4).
pub const MEASURED_ONSET_SPEED_M_S: f64 = 14.2;

/// The measured LCO fundamental frequency at the onset (Hz, Sec. 4 and Fig. 7).
pub const MEASURED_LCO_FREQUENCY_HZ: f64 = 3.38;

/// Airspeeds of the spectra of Fig. 6 (m/s): 12–20 in 0.5 steps, zero preset.
pub const SPECTRA_SPEEDS_M_S: [f64; 3] = [12.0, 20.0, 0.5];

/// Settings of a reproduction. The time step and the initial disturbance are the case's
/// (`[simulation]`). Every field is optional when deserialized (the default fills it in).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Settings {
    /// Lowest airspeed of the bifurcation diagrams (m/s).
    pub speed_min_m_s: f64,
    /// Highest airspeed of the bifurcation diagrams (m/s).
    pub speed_max_m_s: f64,
    /// Airspeed step of the bifurcation diagrams (m/s), >= 0.01.
    pub speed_step_m_s: f64,
    /// Simulated duration of every run (s), >= 2 (the summary is over the last half).
    pub duration_s: f64,
    /// Resolution of the simulated onset of Fig. 16 (m/s; the paper's 0.1).
    pub onset_resolution_m_s: f64,
    /// Airspeed bracket of the simulated onset of Fig. 16 (m/s).
    pub onset_bracket_m_s: [f64; 2],
    /// Preset step of Fig. 16 (deg).
    pub fig16_preset_step_deg: f64,
    /// Largest preset of Fig. 16 (deg).
    pub fig16_preset_max_deg: f64,
    /// Also compute the data of the figures that no check uses: spectra (Figs. 6–7), loops
    /// (Figs. 13–14) and time histories (Fig. 5).
    pub figure_data: bool,
    /// Also continue the periodic branches of every preset of [`PAPER_PRESETS`] over the
    /// airspeed range ([`crate::continuation`]): the unstable LCOs a sweep cannot see and the
    /// kind of each onset. No check uses it (the readings study leaves it out).
    pub continuation: bool,
}

/// Largest number of orbit points per preset of the reproduction's continuation.
pub const CONTINUATION_MAX_POINTS: usize = 150;

/// Largest number of one-period flow maps per preset of the reproduction's continuation (its
/// work limit: about 80 per point; the paper presets need 300–4200).
pub const CONTINUATION_MAX_FLOW_MAPS: usize = 12_000;

impl Default for Settings {
    fn default() -> Self {
        Self {
            speed_min_m_s: 8.0,
            speed_max_m_s: 20.0,
            speed_step_m_s: 0.25,
            duration_s: 20.0,
            onset_resolution_m_s: 0.1,
            onset_bracket_m_s: [5.0, 25.0],
            fig16_preset_step_deg: 0.5,
            fig16_preset_max_deg: 20.0,
            figure_data: true,
            continuation: true,
        }
    }
}

impl Settings {
    /// Check every value (errors name `settings.<field>`).
    pub fn validate(&self) -> Result<()> {
        let pos = |f: &str, v: f64, min: f64| -> Result<()> {
            if v.is_finite() && v >= min {
                Ok(())
            } else {
                Err(Error::invalid(
                    &format!("settings.{f}"),
                    format!("must be a finite number >= {min}, got {v}"),
                ))
            }
        };
        crate::bounds::check("settings.speed_step_m_s", self.speed_step_m_s)?;
        crate::bounds::check("settings.duration_s", self.duration_s)?;
        pos("speed_min_m_s", self.speed_min_m_s, 0.1)?;
        pos("speed_step_m_s", self.speed_step_m_s, 0.01)?;
        pos("duration_s", self.duration_s, 2.0)?;
        pos("onset_resolution_m_s", self.onset_resolution_m_s, 0.001)?;
        pos("fig16_preset_step_deg", self.fig16_preset_step_deg, 0.05)?;
        pos("fig16_preset_max_deg", self.fig16_preset_max_deg, 0.0)?;
        pos("onset_bracket_m_s", self.onset_bracket_m_s[0], 0.1)?;
        if !(self.speed_max_m_s.is_finite() && self.speed_max_m_s > self.speed_min_m_s) {
            return Err(Error::invalid(
                "settings.speed_max_m_s",
                format!(
                    "must be greater than speed_min_m_s ({}), got {}",
                    self.speed_min_m_s, self.speed_max_m_s
                ),
            ));
        }
        if (self.speed_max_m_s - self.speed_min_m_s) / self.speed_step_m_s > 10_000.0 {
            return Err(Error::invalid(
                "settings.speed_step_m_s",
                "more than 10000 airspeeds",
            ));
        }
        let [lo, hi] = self.onset_bracket_m_s;
        if !(hi.is_finite() && hi > lo + self.onset_resolution_m_s) {
            return Err(Error::invalid(
                "settings.onset_bracket_m_s",
                format!("need lo + resolution < hi, got [{lo}, {hi}]"),
            ));
        }
        if self.fig16_preset_max_deg >= 90.0 {
            return Err(Error::invalid(
                "settings.fig16_preset_max_deg",
                "must be below 90 deg",
            ));
        }
        if self.fig16_preset_max_deg / self.fig16_preset_step_deg > 1000.0 {
            return Err(Error::invalid(
                "settings.fig16_preset_step_deg",
                "more than 1000 presets",
            ));
        }
        Ok(())
    }

    /// Airspeeds of the bifurcation diagrams (m/s).
    pub fn speeds(&self) -> Vec<f64> {
        speed_range(self.speed_min_m_s, self.speed_max_m_s, self.speed_step_m_s)
    }

    /// Presets of Fig. 16 (deg): `0, step, 2 step, ... <= max`.
    pub fn fig16_presets(&self) -> Vec<f64> {
        let n = (self.fig16_preset_max_deg / self.fig16_preset_step_deg + 1e-9).floor() as usize;
        (0..=n)
            .map(|i| i as f64 * self.fig16_preset_step_deg)
            .collect()
    }

    /// Number of simulations of a reproduction (an upper bound for the bisections of Fig. 16),
    /// for the work budget.
    pub fn runs(&self) -> usize {
        let n = self.speeds().len();
        let [lo, hi] = self.onset_bracket_m_s;
        let bisect = ((hi - lo) / self.onset_resolution_m_s)
            .log2()
            .ceil()
            .max(0.0) as usize
            + 2;
        let figures = if self.figure_data { 25 } else { 0 };
        n * (PAPER_PRESETS.len() * 3 + 4) + self.fig16_presets().len() * bisect + figures
    }
}

/// Progress of a long computation (the CLI draws bars; the default methods do nothing).
pub trait Progress: Sync {
    /// A stage of `total` steps starts.
    fn stage(&self, _name: &str, _total: u64) {}
    /// One step of the current stage is done.
    fn tick(&self) {}
}

/// No progress report.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoProgress;

impl Progress for NoProgress {}

/// The onset of one preset's bifurcation diagram (`summary.json`'s `presets`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PresetOnset {
    /// Preset (deg).
    pub preset_deg: f64,
    /// Onset of the `up` branch (m/s), if it oscillates anywhere.
    pub onset_speed_m_s: Option<f64>,
    /// Smooth or jump ([`classify_onset`]).
    pub onset_type: Option<OnsetType>,
    /// Airspeed where the fit of pp² through the first oscillating points reaches zero (m/s).
    pub extrapolated_zero_m_s: Option<f64>,
    /// Lowest oscillating airspeed of the `down` branch (m/s).
    pub down_branch_onset_m_s: Option<f64>,
    /// Largest pitch peak-to-peak of the preset over all branches and airspeeds (deg).
    pub max_pitch_pp_deg: f64,
}

/// One preset of Fig. 16 (`summary.json`'s `fig16`; `fig16_onset_vs_preset.csv`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fig16Row {
    /// Preset (deg).
    pub preset_deg: f64,
    /// Eigenvalue flutter speed (m/s); at a kink of the model the `f_a`-branch value.
    pub eigen_speed_m_s: Option<f64>,
    /// Whether the eigenvalue result is at a non-smooth point.
    pub eigen_nonsmooth: bool,
    /// Why there is no eigenvalue result, if the search failed numerically (e.g. no static
    /// equilibrium found at some airspeed); absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub eigen_failure: Option<String>,
    /// Onset by time simulation (m/s), bisection to [`Settings::onset_resolution_m_s`].
    pub simulation_speed_m_s: Option<f64>,
    /// `eigen_speed_m_s` over the zero-preset linear flutter speed.
    pub ratio_eigen: Option<f64>,
    /// `simulation_speed_m_s` over the zero-preset simulated onset.
    pub ratio_simulation: Option<f64>,
}

/// One statement of the paper against our measurement.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PaperCheck {
    /// Stable identifier (the column of `readings.csv`).
    pub id: &'static str,
    /// What the paper says (with its section or figure).
    pub statement: String,
    /// What that statement leads us to expect.
    pub expected: String,
    /// What we measure.
    pub measured: String,
    /// Whether the measurement agrees with the expectation.
    pub agrees: bool,
    /// The criterion of agreement, or a remark.
    pub note: String,
}

/// The identifiers of the checks, in the order of [`ReproductionSummary::paper_checks`].
pub const CHECK_IDS: [&str; 14] = [
    "linear_flutter_speed",
    "lco_frequency_below_measured",
    "smooth_onset_0deg",
    "growth_pattern_change_16ms",
    "linear_aero_same_amplitudes",
    "onset_type_11p5deg",
    "onset_type_12p5deg",
    "onset_type_17p5deg",
    "onset_type_19p5deg",
    "largest_pitch_lco_12p5deg",
    "small_oscillations_low_speed",
    "preset_reduces_plunge",
    "fig16_onset_rises",
    "vortex_onset_at_max_incidence",
];

/// Stall events of one `fresh` run (Fig. 15; `fig15_stall_events.csv`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StallEventRow {
    /// Preset (deg).
    pub preset_deg: f64,
    /// Airspeed (m/s).
    pub speed_m_s: f64,
    /// Mean `|incidence|` at the vortex-shedding onsets of the settled window (deg).
    pub vortex_incidence_deg: Option<f64>,
    /// Mean `|incidence|` at the reattachment starts of the settled window (deg).
    pub reattachment_incidence_deg: Option<f64>,
    /// Largest `|incidence|` of the settled window (deg).
    pub incidence_max_deg: f64,
}

/// Welch power spectra of one run (Figs. 6–7): Hann segments of 8 s of the settled window.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Spectrum {
    /// Airspeed (m/s).
    pub speed_m_s: f64,
    /// Preset (deg).
    pub preset_deg: f64,
    /// Frequencies (Hz), from 0 to [`FigureData::spectra_max_hz`].
    pub frequency_hz: Vec<f64>,
    /// Pitch PSD (deg²/Hz).
    pub psd_pitch_deg2_per_hz: Vec<f64>,
    /// Plunge PSD (mm²/Hz).
    pub psd_plunge_mm2_per_hz: Vec<f64>,
}

/// The last two cycles of one run (Figs. 13–14; `fig13_loops_15p5ms.csv`, …): load loops and
/// phase portraits.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LoopRun {
    /// The figure (`"fig13"` or `"fig14"`).
    pub figure: &'static str,
    /// Label, e.g. `"preset 11.5 deg"`.
    pub label: String,
    /// Airspeed (m/s).
    pub speed_m_s: f64,
    /// Preset (deg).
    pub preset_deg: f64,
    /// Time (s).
    pub t_s: Vec<f64>,
    /// Incidence `tb + theta_p` (deg).
    pub incidence_deg: Vec<f64>,
    /// Angle of attack (deg).
    pub alpha_deg: Vec<f64>,
    /// Lift coefficient.
    pub cl: Vec<f64>,
    /// Moment coefficient about the elastic axis.
    pub cm_ea: Vec<f64>,
    /// Structural pitch (deg).
    pub pitch_deg: Vec<f64>,
    /// Pitch rate (deg/s).
    pub pitch_rate_deg_s: Vec<f64>,
    /// Plunge (mm).
    pub plunge_mm: Vec<f64>,
    /// Plunge rate (mm/s).
    pub plunge_rate_mm_s: Vec<f64>,
}

/// LoopRun column names, in the order of `fig13_loops_15p5ms.csv` after its `case` column.
pub const LOOP_COLUMNS: [&str; 9] = [
    "t_s",
    "incidence_deg",
    "alpha_deg",
    "cl",
    "cm_ea",
    "pitch_deg",
    "pitch_rate_deg_s",
    "plunge_mm",
    "plunge_rate_mm_s",
];

impl LoopRun {
    /// The columns in the order of [`LOOP_COLUMNS`].
    pub fn columns(&self) -> [&[f64]; 9] {
        [
            &self.t_s,
            &self.incidence_deg,
            &self.alpha_deg,
            &self.cl,
            &self.cm_ea,
            &self.pitch_deg,
            &self.pitch_rate_deg_s,
            &self.plunge_mm,
            &self.plunge_rate_mm_s,
        ]
    }
}

/// A time history (Fig. 5).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct History {
    /// Label, e.g. `"wind-off"`.
    pub label: String,
    /// Airspeed (m/s).
    pub speed_m_s: f64,
    /// Time (s).
    pub t_s: Vec<f64>,
    /// Structural pitch (deg).
    pub pitch_deg: Vec<f64>,
    /// Plunge (mm).
    pub plunge_mm: Vec<f64>,
}

/// The data of the figures that no check uses ([`Settings::figure_data`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FigureData {
    /// Upper frequency of [`FigureData::spectra`] (Hz).
    pub spectra_max_hz: f64,
    /// Spectra at zero preset over [`SPECTRA_SPEEDS_M_S`] (Fig. 6), up to 20 Hz.
    pub spectra: Vec<Spectrum>,
    /// Spectrum at the measured onset, 14.2 m/s, zero preset (Fig. 7), up to 25 Hz.
    pub spectrum_onset: Spectrum,
    /// Loops: 15.5 m/s at 0° and 11.5° (Fig. 13), 12 m/s at 12.5°, 17.5°, 19.5° (Fig. 14).
    pub loops: Vec<LoopRun>,
    /// Time histories: wind-off free decay (0.1 m/s, 5 s) and 14.2 m/s (Fig. 5).
    pub histories: Vec<History>,
}

/// The continuation of one preset's periodic branches ([`Settings::continuation`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PresetContinuation {
    /// Preset (deg).
    pub preset_deg: f64,
    /// Hopf points, folds, the branch points (stable and unstable) and the onset; absent if
    /// the continuation failed numerically.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub record: Option<ContinuationRecord>,
    /// Why the continuation failed, if it did.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
}

/// The kind of onset of one preset by continuation (`summary.json`'s `continuation_onsets`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ContinuationOnset {
    /// Preset (deg).
    pub preset_deg: f64,
    /// [`crate::continuation::Onset::kind`], or `failed`.
    pub kind: &'static str,
    /// Airspeed where the equilibrium loses stability (m/s), if in the range.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hopf_speed_m_s: Option<f64>,
    /// Lowest airspeed of a stable cycle in the range (m/s), if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lowest_stable_cycle_m_s: Option<f64>,
    /// One sentence for the report.
    pub sentence: String,
}

impl PresetContinuation {
    /// The onset of this preset for `summary.json`.
    pub fn onset(&self) -> ContinuationOnset {
        match (&self.record, &self.failure) {
            (Some(r), _) => ContinuationOnset {
                preset_deg: self.preset_deg,
                kind: r.onset.kind,
                hopf_speed_m_s: r.onset.hopf_speed_m_s,
                lowest_stable_cycle_m_s: r.onset.lowest_stable_cycle_m_s,
                sentence: r.onset.sentence.clone(),
            },
            (None, f) => ContinuationOnset {
                preset_deg: self.preset_deg,
                kind: "failed",
                hopf_speed_m_s: None,
                lowest_stable_cycle_m_s: None,
                sentence: format!(
                    "The continuation failed: {}",
                    f.as_deref().unwrap_or("no result")
                ),
            },
        }
    }
}

/// What `summary.json` holds: the case, the settings, the onsets, Fig. 16 and the checks.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReproductionSummary {
    /// The case that produced the reproduction (its readings are `case.conventions`).
    pub case: Case,
    /// The settings.
    pub settings: Settings,
    /// Time step of every run (s): the case's `simulation.dt_s`, or a fraction of it if the
    /// structure needs it ([`stable_dt`]).
    pub dt_s: f64,
    /// Linear flutter speed at zero preset, `bl` eigenvalues (m/s).
    pub linear_flutter_speed_m_s: Option<f64>,
    /// Its frequency (Hz).
    pub linear_flutter_frequency_hz: Option<f64>,
    /// Onsets of the paper's presets.
    pub presets: Vec<PresetOnset>,
    /// Fig. 16.
    pub fig16: Vec<Fig16Row>,
    /// The paper's statements against our measurements.
    pub paper_checks: Vec<PaperCheck>,
    /// How many checks agree.
    pub agreeing: usize,
    /// How many checks there are.
    pub total: usize,
    /// The kind of onset of every preset by continuation (empty without
    /// [`Settings::continuation`]).
    pub continuation_onsets: Vec<ContinuationOnset>,
}

/// The reproduction of the paper on one case ([`reproduce`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Reproduction {
    /// `summary.json`.
    pub summary: ReproductionSummary,
    /// Bifurcation diagrams, `bl`, all presets and branches (`bifurcation.csv`).
    pub bifurcation: Vec<SweepPoint>,
    /// Bifurcation diagrams, `bl-attached`, 0° and 11.5°, `up` and `fresh`
    /// (`bifurcation_bl_attached.csv`).
    pub bifurcation_bl_attached: Vec<SweepPoint>,
    /// Stall events of the `fresh` branch (Fig. 15).
    pub stall_events: Vec<StallEventRow>,
    /// Spectra, loops and histories, if [`Settings::figure_data`].
    pub figures: Option<FigureData>,
    /// V-g / V-f diagram at zero preset, `bl`, 0.5 m/s to [`Settings::speed_max_m_s`] every
    /// 0.25 m/s ([`crate::vg`]; a few tens of ms), if [`Settings::figure_data`].
    pub vg: Option<crate::vg::VgRecord>,
    /// The continuation of every preset of [`PAPER_PRESETS`], if [`Settings::continuation`].
    pub continuation: Vec<PresetContinuation>,
}

fn sel(rows: &[SweepPoint], preset: f64, branch: BranchKind) -> Vec<&SweepPoint> {
    rows.iter()
        .filter(|p| p.preset_deg == preset && p.branch == branch)
        .collect()
}

fn pp_at(rows: &[SweepPoint], preset: f64, branch: BranchKind, u: f64) -> Option<&SweepPoint> {
    rows.iter()
        .find(|p| p.preset_deg == preset && p.branch == branch && (p.speed_m_s - u).abs() < 1e-9)
}

fn opt_fmt(v: Option<f64>, digits: usize) -> String {
    v.map(|x| format!("{x:.digits$}"))
        .unwrap_or_else(|| "-".into())
}

fn type_name(t: OnsetType) -> &'static str {
    match t {
        OnsetType::Smooth => "smooth",
        OnsetType::Jump => "jump",
    }
}

/// Run every analysis of the paper on `model`'s case ([`crate::paper`]). `progress` is told
/// about each stage.
pub fn reproduce(
    model: &Model,
    settings: &Settings,
    progress: &dyn Progress,
) -> Result<Reproduction> {
    settings.validate()?;
    let mut sim = model.sim_options();
    sim.duration = settings.duration_s;
    sim.dt = stable_dt(model, sim.dt)?;
    budget::check_command("reproduce", settings.runs(), &sim)?;
    let model_bl = model.clone().with_aero(AeroKind::Bl);
    let model_att = model.clone().with_aero(AeroKind::BlAttached);
    for &u in &[settings.speed_max_m_s, settings.onset_bracket_m_s[1]] {
        model_bl.system(u, 0.0)?;
    }

    // 1. Linear flutter speed at zero preset.
    let (uc0, fc0, flutter_note) = match model_bl.flutter(0.0) {
        Ok(f) => (f.speed_m_s(), f.frequency_hz(), f.record().note),
        Err(e) if !e.is_user_error() => (None, None, e.to_string()),
        Err(e) => return Err(e),
    };

    // 2. Bifurcation diagrams.
    let speeds = settings.speeds();
    let sw = SweepOptions {
        speeds: speeds.clone(),
        presets: PAPER_PRESETS.to_vec(),
        branches: vec![BranchKind::Up, BranchKind::Down, BranchKind::Fresh],
        sim,
    };
    progress.stage(
        "bifurcation diagrams (bl)",
        (speeds.len() * PAPER_PRESETS.len() * 3) as u64,
    );
    let rows = model_bl.sweep(&sw, &|| progress.tick())?;
    let sw_att = SweepOptions {
        presets: vec![0.0, 11.5],
        branches: vec![BranchKind::Up, BranchKind::Fresh],
        ..sw.clone()
    };
    progress.stage("bifurcation (bl-attached)", (speeds.len() * 4) as u64);
    let rows_att = model_att.sweep(&sw_att, &|| progress.tick())?;

    // Onset classification per preset.
    let presets: Vec<PresetOnset> = PAPER_PRESETS
        .iter()
        .map(|&p| {
            let curve = |b: BranchKind| -> Vec<(f64, f64, bool)> {
                sel(&rows, p, b)
                    .iter()
                    .map(|q| (q.speed_m_s, q.pitch_pp_deg(), q.oscillates()))
                    .collect()
            };
            let onset = classify_onset(&curve(BranchKind::Up), Some(&curve(BranchKind::Down)));
            let max_pp = rows
                .iter()
                .filter(|q| q.preset_deg == p)
                .map(|q| q.pitch_pp_deg())
                .fold(0.0, f64::max);
            PresetOnset {
                preset_deg: p,
                onset_speed_m_s: onset.map(|o| o.speed_m_s),
                onset_type: onset.map(|o| o.kind),
                extrapolated_zero_m_s: onset.and_then(|o| o.extrapolated_zero_m_s),
                down_branch_onset_m_s: onset.and_then(|o| o.down_onset_m_s),
                max_pitch_pp_deg: max_pp,
            }
        })
        .collect();

    // 3. Fig. 16: onset vs preset, eigenvalues and simulation.
    let presets16 = settings.fig16_presets();
    progress.stage("flutter onset vs preset", presets16.len() as u64);
    let fig16 = fig16_rows(&model_bl, settings, &presets16, uc0, &sim, progress)?;

    // Fig. 15: stall events of the fresh branch.
    let stall_events: Vec<StallEventRow> = PAPER_PRESETS
        .iter()
        .flat_map(|&p| sel(&rows, p, BranchKind::Fresh))
        .map(|q| StallEventRow {
            preset_deg: q.preset_deg,
            speed_m_s: q.speed_m_s,
            vortex_incidence_deg: q.vortex_incidence_deg,
            reattachment_incidence_deg: q.reattachment_incidence_deg,
            incidence_max_deg: q.incidence_max_deg,
        })
        .collect();

    let figures = if settings.figure_data {
        Some(figure_data(&model_bl, &sim, progress)?)
    } else {
        None
    };
    let vg = if settings.figure_data {
        let speeds = speed_range(0.5, settings.speed_max_m_s, 0.25);
        Some(model_bl.stability_sweep(&speeds, 0.0)?)
    } else {
        None
    };
    let continuation = if settings.continuation {
        continue_presets(&model_bl, settings, progress)?
    } else {
        Vec::new()
    };
    let continuation_onsets = continuation.iter().map(|c| c.onset()).collect();

    let paper_checks = checks(&Measured {
        uc0,
        fc0,
        flutter_note,
        speeds: &speeds,
        rows: &rows,
        rows_att: &rows_att,
        presets: &presets,
        fig16: &fig16,
    });
    let agreeing = paper_checks.iter().filter(|c| c.agrees).count();
    let total = paper_checks.len();
    Ok(Reproduction {
        summary: ReproductionSummary {
            case: model.case().clone(),
            settings: *settings,
            dt_s: sim.dt,
            linear_flutter_speed_m_s: uc0,
            linear_flutter_frequency_hz: fc0,
            presets,
            fig16,
            paper_checks,
            agreeing,
            total,
            continuation_onsets,
        },
        bifurcation: rows,
        bifurcation_bl_attached: rows_att,
        stall_events,
        figures,
        vg,
        continuation,
    })
}

/// The continuation of every preset of [`PAPER_PRESETS`] over the settings' airspeed range
/// (in parallel, one task per preset; at most [`CONTINUATION_MAX_POINTS`] points and
/// [`CONTINUATION_MAX_FLOW_MAPS`] flow maps each). A
/// numerical failure is reported in the preset's row, an invalid input as an error.
fn continue_presets(
    model: &Model,
    settings: &Settings,
    progress: &dyn Progress,
) -> Result<Vec<PresetContinuation>> {
    progress.stage(
        "continuation of the LCO branches",
        PAPER_PRESETS.len() as u64,
    );
    PAPER_PRESETS
        .par_iter()
        .map(|&p| {
            let mut opt =
                model.continuation_options(settings.speed_min_m_s, settings.speed_max_m_s);
            opt.preset_deg = p;
            opt.max_points = CONTINUATION_MAX_POINTS;
            opt.max_flow_maps = CONTINUATION_MAX_FLOW_MAPS;
            opt.settle_duration_s = settings.duration_s;
            let row = match model.continuation(&opt) {
                Ok(c) => PresetContinuation {
                    preset_deg: p,
                    record: Some(c.record()),
                    failure: None,
                },
                Err(e) if !e.is_user_error() => PresetContinuation {
                    preset_deg: p,
                    record: None,
                    failure: Some(e.to_string()),
                },
                Err(e) => return Err(e),
            };
            progress.tick();
            Ok(row)
        })
        .collect()
}

/// Fig. 16: the eigenvalue flutter speed (a numerical failure of the search is reported in the
/// row, not as an error) and the simulated onset of every preset, in parallel; ratios to the
/// zero-preset values.
fn fig16_rows(
    model: &Model,
    settings: &Settings,
    presets: &[f64],
    uc0: Option<f64>,
    sim: &SimOptions,
    progress: &dyn Progress,
) -> Result<Vec<Fig16Row>> {
    let [lo, hi] = settings.onset_bracket_m_s;
    let mut rows = presets
        .par_iter()
        .map(|&p| {
            let (eigen, nonsmooth, failure) = match model.flutter(p) {
                Ok(rep) => match rep.outcome {
                    Flutter::Flutter { speed_m_s, .. } => (Some(speed_m_s), false, None),
                    Flutter::NonSmooth {
                        branch_speeds_m_s, ..
                    } => (branch_speeds_m_s.first().copied(), true, None),
                    Flutter::None { .. } => (None, false, None),
                },
                Err(e) if !e.is_user_error() => (None, false, Some(e.to_string())),
                Err(e) => return Err(e),
            };
            let s = onset_by_simulation(model, p, lo, hi, settings.onset_resolution_m_s, sim)?;
            progress.tick();
            Ok(Fig16Row {
                preset_deg: p,
                eigen_speed_m_s: eigen,
                eigen_nonsmooth: nonsmooth,
                eigen_failure: failure,
                simulation_speed_m_s: s,
                ratio_eigen: None,
                ratio_simulation: None,
            })
        })
        .collect::<Result<Vec<Fig16Row>>>()?;
    let uc0_sim = rows
        .first()
        .filter(|r| r.preset_deg == 0.0)
        .and_then(|r| r.simulation_speed_m_s);
    for r in &mut rows {
        r.ratio_eigen = r.eigen_speed_m_s.zip(uc0).map(|(u, u0)| u / u0);
        r.ratio_simulation = r.simulation_speed_m_s.zip(uc0_sim).map(|(u, u0)| u / u0);
    }
    Ok(rows)
}

/// The time step of a reproduction: the case's `dt`, halved until `dt |lambda|` <=
/// [`MAX_DT_TIMES_EIGENVALUE`] for the fastest wind-off eigenvalue `lambda` of the structure.
///
/// The exponential integrator treats the aerodynamic lags exactly but the structure
/// explicitly (RK4 stages, stable for `dt |lambda|` below about 2.8); with the damping reading
/// A3 `dimensional-si` the section has a mode at about −3800 1/s (−4800 1/s with the air), so
/// the 1 ms step of the paper's case would make every simulation diverge numerically. The
/// other readings of the paper's case keep the case's step (their fastest wind-off mode is
/// below 70 1/s).
pub fn stable_dt(model: &Model, dt: f64) -> Result<f64> {
    let (modes, reals) = crate::stability::wind_off_modes(model.section())?;
    let fastest = modes
        .iter()
        .map(|m| 2.0 * std::f64::consts::PI * m.natural_frequency_hz)
        .chain(reals.iter().map(|r| r.abs()))
        .fold(0.0, f64::max);
    let mut dt = dt;
    for _ in 0..20 {
        if dt * fastest <= MAX_DT_TIMES_EIGENVALUE {
            break;
        }
        dt *= 0.5;
    }
    Ok(dt)
}

/// Largest `dt |lambda|` of [`stable_dt`] for the fastest wind-off eigenvalue (a margin of
/// 2.8 over the air's added damping and the RK4 stability limit).
pub const MAX_DT_TIMES_EIGENVALUE: f64 = 1.0;

/// Start time of the last `cycles` cycles of a run (s).
fn last_cycles_from(sim: &Simulation, cycles: f64) -> f64 {
    let end = sim.series.t.last().copied().unwrap_or(0.0);
    let f = sim.summary.frequency_hz.unwrap_or(3.5).max(0.5);
    end - cycles / f
}

/// Welch spectrum of the settled part of `s`, whose series is sampled every `sample_s` (s).
fn spectrum(s: &Simulation, speed: f64, preset: f64, sample_s: f64, fmax: f64) -> Spectrum {
    let ts = &s.series;
    let fs = 1.0 / sample_s;
    let nper = (8.0 * fs) as usize;
    let k0 = ts.t.partition_point(|&t| t < s.summary.window_s[0]);
    let (fr, pp) = welch(&ts.pitch_deg[k0..], fs, nper);
    let (_, ph) = welch(&ts.plunge_mm[k0..], fs, nper);
    let kmax = fr.partition_point(|&x| x <= fmax);
    Spectrum {
        speed_m_s: speed,
        preset_deg: preset,
        frequency_hz: fr[..kmax].to_vec(),
        psd_pitch_deg2_per_hz: pp[..kmax].to_vec(),
        psd_plunge_mm2_per_hz: ph[..kmax].to_vec(),
    }
}

fn loop_run(figure: &'static str, speed: f64, preset: f64, s: &Simulation) -> LoopRun {
    let ts = &s.series;
    let k = ts.t.partition_point(|&t| t < last_cycles_from(s, 2.0));
    LoopRun {
        figure,
        label: format!("preset {preset} deg"),
        speed_m_s: speed,
        preset_deg: preset,
        t_s: ts.t[k..].to_vec(),
        incidence_deg: ts.incidence_deg[k..].to_vec(),
        alpha_deg: ts.alpha_deg[k..].to_vec(),
        cl: ts.cl[k..].to_vec(),
        cm_ea: ts.cm_ea[k..].to_vec(),
        pitch_deg: ts.pitch_deg[k..].to_vec(),
        pitch_rate_deg_s: ts.pitch_rate_deg_s[k..].to_vec(),
        plunge_mm: ts.plunge_mm[k..].to_vec(),
        plunge_rate_mm_s: ts.plunge_rate_mm_s[k..].to_vec(),
    }
}

fn history(label: &str, speed: f64, s: Simulation) -> History {
    History {
        label: label.into(),
        speed_m_s: speed,
        t_s: s.series.t,
        pitch_deg: s.series.pitch_deg,
        plunge_mm: s.series.plunge_mm,
    }
}

/// Spectra (Figs. 6–7), loops (Figs. 13–14) and time histories (Fig. 5), in parallel.
fn figure_data(model: &Model, sim: &SimOptions, progress: &dyn Progress) -> Result<FigureData> {
    let [a, b, step] = SPECTRA_SPEEDS_M_S;
    let spec_speeds = speed_range(a, b, step);
    let mut s5 = *sim;
    s5.duration = 5.0_f64.min(sim.duration);
    // (speed, preset, options) of every run: spectra, 14.2 m/s, loops, wind-off.
    let mut runs: Vec<(f64, f64, SimOptions)> =
        spec_speeds.iter().map(|&u| (u, 0.0, *sim)).collect();
    runs.push((MEASURED_ONSET_SPEED_M_S, 0.0, *sim));
    for (u, p) in [
        (15.5, 0.0),
        (15.5, 11.5),
        (12.0, 12.5),
        (12.0, 17.5),
        (12.0, 19.5),
    ] {
        runs.push((u, p, *sim));
    }
    // Wind-off: 0.1 m/s (aerodynamic forces ~1e-4 of those at 14 m/s).
    runs.push((0.1, 0.0, s5));
    progress.stage("spectra, loops, histories", runs.len() as u64);
    let mut sims = runs
        .par_iter()
        .map(|(u, p, o)| {
            let r = model.simulate(*u, *p, o);
            progress.tick();
            r
        })
        .collect::<Result<Vec<Simulation>>>()?;
    let dt = sim.sample_dt * sim.output_every as f64;
    let n = spec_speeds.len();
    let spectra = spec_speeds
        .iter()
        .zip(&sims[..n])
        .map(|(&u, s)| spectrum(s, u, 0.0, dt, 20.0))
        .collect();
    let onset = &sims[n];
    let spectrum_onset = spectrum(onset, MEASURED_ONSET_SPEED_M_S, 0.0, dt, 25.0);
    let loops = (0..5)
        .map(|i| {
            let (u, p, _) = runs[n + 1 + i];
            loop_run(
                if i < 2 { "fig13" } else { "fig14" },
                u,
                p,
                &sims[n + 1 + i],
            )
        })
        .collect();
    let woff = sims
        .pop()
        .ok_or_else(|| Error::numerical("paper figures", "no wind-off run"))?;
    let s142 = sims.swap_remove(n);
    Ok(FigureData {
        spectra_max_hz: 20.0,
        spectra,
        spectrum_onset,
        loops,
        histories: vec![
            history("wind-off", 0.1, woff),
            history("14.2 m/s", MEASURED_ONSET_SPEED_M_S, s142),
        ],
    })
}

/// What the checks are computed from.
struct Measured<'a> {
    uc0: Option<f64>,
    fc0: Option<f64>,
    flutter_note: String,
    speeds: &'a [f64],
    rows: &'a [SweepPoint],
    rows_att: &'a [SweepPoint],
    presets: &'a [PresetOnset],
    fig16: &'a [Fig16Row],
}

fn check(
    id: &'static str,
    statement: &str,
    expected: &str,
    measured: String,
    agrees: bool,
    note: &str,
) -> PaperCheck {
    PaperCheck {
        id,
        statement: statement.into(),
        expected: expected.into(),
        measured,
        agrees,
        note: note.into(),
    }
}

/// The 14 checks, in the order of [`CHECK_IDS`].
fn checks(m: &Measured<'_>) -> Vec<PaperCheck> {
    let rows = m.rows;
    let mut out = Vec::with_capacity(CHECK_IDS.len());
    let u_paper = PAPER_LINEAR_FLUTTER_SPEED_M_S;
    out.push(match m.uc0 {
        Some(u) => {
            let d = (u - u_paper) / u_paper;
            check(
                CHECK_IDS[0],
                "Linear flutter speed, numerical model, zero preset (Sec. 4)",
                "13.71 m/s",
                format!("{u:.4} m/s ({:+.1} %)", 100.0 * d),
                d.abs() < 0.05,
                "agreement = within 5 %; see docs/validation.md for the readings study",
            )
        }
        None => check(
            CHECK_IDS[0],
            "Linear flutter speed, numerical model, zero preset (Sec. 4)",
            "13.71 m/s",
            format!("no flutter speed: {}", m.flutter_note),
            false,
            "agreement = within 5 %; see docs/validation.md for the readings study",
        ),
    });
    let f_on = sel(rows, 0.0, BranchKind::Fresh)
        .iter()
        .find(|p| p.oscillates())
        .and_then(|p| p.frequency_hz);
    out.push(check(
        CHECK_IDS[1],
        "The model predicts LCO frequencies lower than the measured 3.38 Hz at onset (Fig. 10)",
        "< 3.38 Hz",
        format!(
            "flutter {} Hz; first LCO {} Hz",
            opt_fmt(m.fc0, 3),
            opt_fmt(f_on, 3)
        ),
        f_on.is_some_and(|f| f < MEASURED_LCO_FREQUENCY_HZ),
        "the first oscillating airspeed of the fresh branch at zero preset",
    ));
    let onset_of = |p: f64| m.presets.iter().find(|r| r.preset_deg == p);
    let o0 = onset_of(0.0);
    out.push(check(
        CHECK_IDS[2],
        "Zero preset: LCOs grow smoothly from the onset (Fig. 8)",
        "smooth onset",
        match o0.and_then(|o| o.onset_type.zip(o.onset_speed_m_s).map(|t| (o, t))) {
            Some((o, (t, u))) => format!(
                "{} onset at {u} m/s (pp² extrapolates to zero at {})",
                type_name(t),
                o.extrapolated_zero_m_s
                    .map(|z| format!("{z:.2} m/s"))
                    .unwrap_or("-".into())
            ),
            None => "no onset in the sweep".into(),
        },
        o0.is_some_and(|o| o.onset_type == Some(OnsetType::Smooth)),
        "criterion in docs/model.md (pp^2 extrapolates to zero at the onset, no hysteresis)",
    ));
    // Growth pattern change near 16 m/s.
    let pp0 = |u: f64| {
        pp_at(rows, 0.0, BranchKind::Fresh, u).map(|p| (p.pitch_pp_deg(), p.plunge_pp_mm()))
    };
    let statement = "Zero preset, above ~16 m/s: pitch LCO growth rate drops and plunge amplitude slightly reduces (Fig. 8)";
    let expected = "d(pitch pp)/dU drops; plunge pp decreases";
    out.push(match (pp0(14.5), pp0(16.0), pp0(19.5)) {
        (Some(a), Some(b), Some(c)) => {
            let s1 = (b.0 - a.0) / 1.5;
            let s2 = (c.0 - b.0) / 3.5;
            let h2 = (c.1 - b.1) / 3.5;
            check(
                CHECK_IDS[3],
                statement,
                expected,
                format!("pitch: {s1:.2} deg/(m/s) on 14.5-16, {s2:.2} on 16-19.5; plunge: {h2:+.2} mm/(m/s) on 16-19.5"),
                s2 < s1 && h2 < 0.0,
                "",
            )
        }
        _ => check(
            CHECK_IDS[3],
            statement,
            expected,
            "needs 14.5, 16 and 19.5 m/s on the airspeed grid".into(),
            false,
            "",
        ),
    });
    // bl-attached equals bl below 16 m/s at zero preset.
    let mut worst: f64 = 0.0;
    for p in sel(rows, 0.0, BranchKind::Fresh) {
        if p.speed_m_s < 16.0 && p.oscillates() && p.pitch_pp_deg() > 1.0 {
            if let Some(q) = pp_at(m.rows_att, 0.0, BranchKind::Fresh, p.speed_m_s) {
                worst = worst.max((q.pitch_pp_deg() - p.pitch_pp_deg()).abs() / p.pitch_pp_deg());
            }
        }
    }
    out.push(check(
        CHECK_IDS[4],
        "Zero preset: linear aerodynamics (8 states) gives the same LCO amplitudes below ~16 m/s (Sec. 4)",
        "same amplitudes",
        format!("largest pitch pp difference below 16 m/s: {:.1} %", 100.0 * worst),
        worst < 0.1,
        "agreement = within 10 %",
    ));
    for (i, (p, want)) in [
        (11.5, OnsetType::Jump),
        (12.5, OnsetType::Smooth),
        (17.5, OnsetType::Jump),
        (19.5, OnsetType::Jump),
    ]
    .into_iter()
    .enumerate()
    {
        let o = onset_of(p);
        let got = o.and_then(|o| o.onset_type);
        out.push(check(
            CHECK_IDS[5 + i],
            &format!("Preset {p} deg: onset type (Figs. 11-12)"),
            type_name(want),
            match o.and_then(|o| o.onset_type.zip(o.onset_speed_m_s)) {
                Some((t, u)) => format!("{} at {u} m/s", type_name(t)),
                None => "no onset in the sweep".into(),
            },
            got == Some(want),
            "",
        ));
    }
    let best = largest_pitch_preset(m.presets);
    out.push(check(
        CHECK_IDS[9],
        "12.5 deg preset has the largest peak-to-peak pitch LCOs among the presets (Sec. 4)",
        "12.5 deg",
        format!(
            "largest at {} deg ({})",
            best.map(|b| b.to_string()).unwrap_or("-".into()),
            m.presets
                .iter()
                .map(|r| format!("{}: {:.1}", r.preset_deg, r.max_pitch_pp_deg))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        best == Some(12.5),
        "largest pitch pp over the airspeed range, any branch",
    ));
    let u_low = m.speeds.first().copied().unwrap_or(f64::NAN);
    let low = |p: f64| {
        pp_at(rows, p, BranchKind::Fresh, u_low).map(|q| (q.oscillates(), q.pitch_pp_deg()))
    };
    let (l175, l195) = (low(17.5), low(19.5));
    let desc = |l: Option<(bool, f64)>| match l {
        Some((true, pp)) => format!("oscillates ({pp:.2} deg pp)"),
        Some((false, _)) => "decays".to_string(),
        None => "-".to_string(),
    };
    out.push(check(
        CHECK_IDS[10],
        "17.5 and 19.5 deg: small oscillations even at low airspeed (Sec. 4)",
        "persistent small oscillations at the lowest airspeed",
        format!(
            "at {u_low} m/s: 17.5 deg {}, 19.5 deg {}",
            desc(l175),
            desc(l195)
        ),
        l175.is_some_and(|x| x.0) && l195.is_some_and(|x| x.0),
        "",
    ));
    let h = |p: f64| pp_at(rows, p, BranchKind::Fresh, 15.5).map(|q| q.plunge_pp_mm());
    let h0 = h(0.0);
    let others: Vec<Option<f64>> = PAPER_PRESETS[1..].iter().map(|&p| h(p)).collect();
    out.push(check(
        CHECK_IDS[11],
        "Nonzero presets strongly reduce the plunge LCO amplitude (Figs. 12-13)",
        "plunge pp(preset) << plunge pp(0) at the same airspeed",
        format!(
            "at 15.5 m/s: 0 deg {} mm; {}",
            opt_fmt(h0, 1),
            PAPER_PRESETS[1..]
                .iter()
                .zip(&others)
                .map(|(p, v)| format!("{p} deg {} mm", opt_fmt(*v, 1)))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        h0.is_some_and(|h0| others.iter().all(|v| v.is_some_and(|v| v < 0.7 * h0))),
        "strongly = below 70 % of the zero-preset value",
    ));
    let r10 = m
        .fig16
        .iter()
        .find(|r| r.preset_deg == 10.0)
        .and_then(|r| r.ratio_simulation);
    let rmax = fig16_max_ratio(m.fig16);
    out.push(check(
        CHECK_IDS[12],
        "Flutter onset rises by ~10 % with preset up to ~10 deg, then falls sharply (Fig. 16)",
        "Uc/Uc0 ~ 1.1 at 10 deg",
        format!(
            "simulation: max Uc/Uc0 over 0-10 deg {}, at 10 deg {}",
            opt_fmt(rmax, 3),
            opt_fmt(r10, 3)
        ),
        rmax.is_some_and(|r| r > 1.05),
        "agreement = the simulated onset rises by more than 5 % somewhere in 0-10 deg",
    ));
    let gaps: Vec<f64> = rows
        .iter()
        .filter(|p| p.branch == BranchKind::Fresh)
        .filter_map(|p| p.vortex_incidence_deg.map(|v| p.incidence_max_deg - v))
        .collect();
    let mean_gap = (!gaps.is_empty()).then(|| gaps.iter().sum::<f64>() / gaps.len() as f64);
    out.push(check(
        CHECK_IDS[13],
        "The incidence at vortex-shedding onset is almost the maximum incidence reached (Fig. 15 vs 11)",
        "onset incidence ~ max incidence",
        match mean_gap {
            Some(g) => format!(
                "max incidence minus onset incidence: mean {g:.2} deg over {} runs with stall",
                gaps.len()
            ),
            None => "no run reaches stall".into(),
        },
        mean_gap.is_some_and(|g| g < 3.0),
        "agreement = within 3 deg on average",
    ));
    out
}

/// The preset with the largest pitch peak-to-peak (the last of equal ones), if any.
fn largest_pitch_preset(presets: &[PresetOnset]) -> Option<f64> {
    presets
        .iter()
        .max_by(|a, b| a.max_pitch_pp_deg.total_cmp(&b.max_pitch_pp_deg))
        .map(|r| r.preset_deg)
}

/// The largest simulated `Uc/Uc0` of Fig. 16 over presets 0–10°.
fn fig16_max_ratio(fig16: &[Fig16Row]) -> Option<f64> {
    fig16
        .iter()
        .filter(|r| r.preset_deg <= 10.0)
        .filter_map(|r| r.ratio_simulation)
        .reduce(f64::max)
}

/// Column names of `readings.csv` before the one column per check (named by [`CHECK_IDS`],
/// `yes`/`no`).
pub const READINGS_COLUMNS: [&str; 10] = [
    "plunge_length",
    "plunge_stiffness",
    "damping",
    "pitch_spring_reference",
    "linear_flutter_speed_m_s",
    "linear_flutter_frequency_hz",
    "fig16_max_ratio",
    "largest_pitch_pp_preset_deg",
    "agreeing",
    "total",
];

/// One check's outcome in the readings study.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CheckOutcome {
    /// The check ([`CHECK_IDS`]).
    pub id: &'static str,
    /// Whether it agrees.
    pub agrees: bool,
}

/// One reading of the study (a row of `readings.csv`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReadingRow {
    /// A1.
    pub plunge_length: PlungeLength,
    /// A2.
    pub plunge_stiffness: PlungeStiffness,
    /// A3.
    pub damping: DampingScaling,
    /// A8.
    pub pitch_spring_reference: PitchSpringReference,
    /// Linear flutter speed at zero preset (m/s).
    pub linear_flutter_speed_m_s: Option<f64>,
    /// Its frequency (Hz).
    pub linear_flutter_frequency_hz: Option<f64>,
    /// Largest simulated `Uc/Uc0` of Fig. 16 over presets 0–10° (the paper: about 1.1).
    pub fig16_max_ratio: Option<f64>,
    /// Preset with the largest pitch peak-to-peak LCO (deg; the paper: 12.5).
    pub largest_pitch_pp_preset_deg: Option<f64>,
    /// Number of agreeing checks.
    pub agreeing: usize,
    /// Number of checks.
    pub total: usize,
    /// Each check, in the order of [`CHECK_IDS`].
    pub checks: Vec<CheckOutcome>,
    /// Time step of the reading's simulations (s; [`stable_dt`]).
    pub dt_s: f64,
}

impl ReadingRow {
    /// The conventions of this reading on top of `base` (A4–A7 unchanged).
    pub fn conventions(&self, base: &Conventions) -> Conventions {
        Conventions {
            plunge_length: self.plunge_length,
            plunge_stiffness: self.plunge_stiffness,
            damping: self.damping,
            pitch_spring_reference: self.pitch_spring_reference,
            ..*base
        }
    }

    /// Distance of the linear flutter speed from the paper's 13.71 m/s (m/s; infinite if none).
    pub fn flutter_speed_error_m_s(&self) -> f64 {
        self.linear_flutter_speed_m_s
            .map(|u| (u - PAPER_LINEAR_FLUTTER_SPEED_M_S).abs())
            .unwrap_or(f64::INFINITY)
    }
}

/// The readings study ([`readings`]; `readings.json` of `reproduce --readings`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReadingsStudy {
    /// The case the readings were applied to (its A4–A7 are kept).
    pub case_name: String,
    /// The settings of every reproduction.
    pub settings: Settings,
    /// The checks, in column order.
    pub check_ids: Vec<&'static str>,
    /// One row per reading: A1 (semichord, chord) × A2 (as-printed, total-mass) × A3
    /// (as-printed, per-airfoil-mass, per-total-mass, dimensional-si) × A8 (structural,
    /// preset-loaded), A8 varying fastest.
    pub rows: Vec<ReadingRow>,
    /// Index of the best reading: most agreeing checks, ties broken by the distance of the
    /// linear flutter speed to 13.71 m/s, then by row order.
    pub best: usize,
}

/// The 32 readings A1 × A2 × A3 × A8 on top of `base` (A4–A7 unchanged), in the row order of
/// [`ReadingsStudy::rows`].
pub fn readings_grid(base: &Conventions) -> Vec<Conventions> {
    let mut out = Vec::with_capacity(32);
    for pl in [PlungeLength::Semichord, PlungeLength::Chord] {
        for ps in [PlungeStiffness::AsPrinted, PlungeStiffness::TotalMass] {
            for d in [
                DampingScaling::AsPrinted,
                DampingScaling::PerAirfoilMass,
                DampingScaling::PerTotalMass,
                DampingScaling::DimensionalSi,
            ] {
                for r in [
                    PitchSpringReference::Structural,
                    PitchSpringReference::PresetLoaded,
                ] {
                    out.push(Conventions {
                        plunge_length: pl,
                        plunge_stiffness: ps,
                        damping: d,
                        pitch_spring_reference: r,
                        ..*base
                    });
                }
            }
        }
    }
    out
}

/// The row of one reading from its reproduction.
pub fn reading_row(summary: &ReproductionSummary) -> ReadingRow {
    let c = &summary.case.conventions;
    ReadingRow {
        plunge_length: c.plunge_length,
        plunge_stiffness: c.plunge_stiffness,
        damping: c.damping,
        pitch_spring_reference: c.pitch_spring_reference,
        linear_flutter_speed_m_s: summary.linear_flutter_speed_m_s,
        linear_flutter_frequency_hz: summary.linear_flutter_frequency_hz,
        fig16_max_ratio: fig16_max_ratio(&summary.fig16),
        largest_pitch_pp_preset_deg: largest_pitch_preset(&summary.presets),
        agreeing: summary.agreeing,
        total: summary.total,
        checks: summary
            .paper_checks
            .iter()
            .map(|c| CheckOutcome {
                id: c.id,
                agrees: c.agrees,
            })
            .collect(),
        dt_s: summary.dt_s,
    }
}

/// The readings study: the paper checks of [`reproduce`] (without figure data) for each of the
/// 32 readings of [`readings_grid`] applied to `case`, in parallel (one rayon task per reading,
/// each itself parallel); `progress` ticks once per reading. Deterministic.
pub fn readings(
    case: &Case,
    settings: &Settings,
    progress: &dyn Progress,
) -> Result<ReadingsStudy> {
    let settings = Settings {
        figure_data: false,
        continuation: false,
        ..*settings
    };
    settings.validate()?;
    let grid = readings_grid(&case.conventions);
    let sim = crate::budget::run_options(
        Model::new(case)?.sim_options(),
        Some(settings.duration_s),
        None,
    )?;
    budget::check_command("reproduce --readings", grid.len() * settings.runs(), &sim)?;
    progress.stage("readings A1 x A2 x A3 x A8", grid.len() as u64);
    let rows = grid
        .par_iter()
        .map(|conv| {
            let mut c = case.clone();
            c.conventions = *conv;
            let model = Model::new(&c)?;
            let r = reproduce(&model, &settings, &NoProgress).map_err(|e| {
                Error::numerical(
                    "readings study",
                    format!(
                        "reading {} / {} / {} / {}: {e}",
                        serde_name(&conv.plunge_length),
                        serde_name(&conv.plunge_stiffness),
                        serde_name(&conv.damping),
                        conv.pitch_spring_reference.as_str()
                    ),
                )
            })?;
            progress.tick();
            Ok(reading_row(&r.summary))
        })
        .collect::<Result<Vec<ReadingRow>>>()?;
    let best = best_reading(&rows);
    Ok(ReadingsStudy {
        case_name: case.name.clone(),
        settings,
        check_ids: CHECK_IDS.to_vec(),
        rows,
        best,
    })
}

/// Index of the best row: most agreeing checks, then the smallest distance of the linear
/// flutter speed to 13.71 m/s, then the first.
pub fn best_reading(rows: &[ReadingRow]) -> usize {
    let mut best = 0;
    for (i, r) in rows.iter().enumerate().skip(1) {
        let b = &rows[best];
        if r.agreeing > b.agreeing
            || (r.agreeing == b.agreeing
                && r.flutter_speed_error_m_s() < b.flutter_speed_error_m_s())
        {
            best = i;
        }
    }
    best
}

/// The kebab-case name of a unit enum as in case files.
pub fn serde_name<T: Serialize>(v: &T) -> String {
    serde_json::to_value(v)
        .ok()
        .and_then(|v| v.as_str().map(String::from))
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_has_32_distinct_readings_with_a8_fastest() {
        let g = readings_grid(&Conventions::default());
        assert_eq!(g.len(), 32);
        for (i, a) in g.iter().enumerate() {
            for b in &g[i + 1..] {
                assert_ne!(a, b);
            }
        }
        assert_eq!(
            g[0].pitch_spring_reference,
            PitchSpringReference::Structural
        );
        assert_eq!(
            g[1].pitch_spring_reference,
            PitchSpringReference::PresetLoaded
        );
        assert_eq!(g[31].plunge_length, PlungeLength::Chord);
    }

    #[test]
    fn settings_are_validated_and_fig16_presets_are_inclusive() {
        let s = Settings::default();
        assert!(s.validate().is_ok());
        assert_eq!(s.fig16_presets().len(), 41);
        assert_eq!(s.speeds().len(), 49);
        for bad in [
            Settings {
                speed_step_m_s: 0.0,
                ..s
            },
            Settings {
                duration_s: 1.0,
                ..s
            },
            Settings {
                speed_max_m_s: 7.0,
                ..s
            },
            Settings {
                onset_bracket_m_s: [5.0, 5.05],
                ..s
            },
        ] {
            let e = bad.validate().unwrap_err().to_string();
            assert!(e.contains("settings."), "{e}");
        }
    }

    #[test]
    fn best_reading_ranks_by_agreement_then_flutter_speed() {
        let row = |agreeing, u: Option<f64>| ReadingRow {
            plunge_length: PlungeLength::Semichord,
            plunge_stiffness: PlungeStiffness::TotalMass,
            damping: DampingScaling::PerAirfoilMass,
            pitch_spring_reference: PitchSpringReference::Structural,
            linear_flutter_speed_m_s: u,
            linear_flutter_frequency_hz: None,
            fig16_max_ratio: None,
            largest_pitch_pp_preset_deg: None,
            agreeing,
            total: 14,
            checks: vec![],
            dt_s: 1e-3,
        };
        let rows = [
            row(8, Some(13.0)),
            row(9, None),
            row(9, Some(14.0)),
            row(9, Some(13.5)),
            row(7, Some(13.71)),
        ];
        assert_eq!(best_reading(&rows), 3);
    }
}
