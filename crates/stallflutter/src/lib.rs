//! # stallflutter
//!
//! Nonlinear aeroelastic analysis of airfoil sections: a 2-DOF pitch–plunge typical section
//! with nonlinear springs and a preset incidence, coupled to the 12-state Beddoes–Leishman
//! dynamic-stall model, after dos Santos, Pereira & Marques (2017), *J. Fluids Struct.* 74,
//! 19–34. Time simulation, static equilibrium, eigenvalue stability and flutter speed,
//! bifurcation sweeps, the prescribed-motion driver, measured-signal tools, and the paper's
//! reproduction with its checks and the study of its readings ([`paper`]).
//!
//! [`Model`] is the facade: one per case, with a method per analysis. Every command of the CLI
//! and every function of the Python bindings prints or returns a serde record of this crate
//! ([`records`]), so the two front ends are equal by construction; work budgets are checked up
//! front ([`budget`]).
//!
//! Every input ends (`docs/reliability.md`): every number of a case and every argument is
//! checked against its plausible range before any numerics ([`bounds`]); files are read
//! through one size-limited reader ([`input`]); errors are typed, with exit codes
//! ([`Error::exit_code`]); every record is checked for non-finite numbers before it is
//! serialised ([`finite`]); long computations stop on request ([`interrupt`]).
//!
//! ```
//! use stallflutter::{Case, Model};
//!
//! let model = Model::new(&Case::dos_santos_2017())?;
//! let report = model.flutter(0.0)?;
//! let u = report.speed_m_s().expect("the zero-preset case flutters");
//! assert!(u > 10.0 && u < 20.0);
//!
//! let sim = model.simulate(15.5, 0.0, &model.sim_options())?;
//! assert_eq!(sim.summary.response.as_str(), "lco");
//! # Ok::<(), stallflutter::Error>(())
//! ```
#![warn(missing_docs)]
// Index loops over state components read like the equations they implement.
#![allow(clippy::needless_range_loop)]

pub mod aero;
pub mod bounds;
pub mod budget;
pub mod case;
pub mod continuation;
pub mod driver;
pub mod error;
pub mod finite;
pub mod input;
pub mod integrate;
pub mod interrupt;
pub mod measured;
pub mod paper;
pub mod records;
pub mod response;
pub mod spring;
pub mod stability;
pub mod structure;
pub mod sweep;
pub mod system;
pub mod ua_driver;
pub mod vg;

pub use case::{AeroKind, Case};
pub use error::{Error, Result};
pub use records::{FlutterRecord, FlutterReport, SimulationRecord};

use aero::beddoes_leishman::{BeddoesLeishman, BlOptions, BlVariant};
use aero::potential::{QuasiSteady, Wagner};
use aero::theodorsen::{LiftDeficiency, PkSection};
use aero::AnyAero;
use case::{LiftTangential, PlungeLength};
use integrate::{Initial, SimOptions, Simulation};
use measured::MeasuredFrame;
use records::{FlutterRecords, PitchingRecord, SweepRecord};
use stability::{FlutterOptions, Stability};
use structure::Section;
use sweep::{SweepOptions, SweepPoint};
use system::System;

/// A validated case turned into the model's equations.
#[derive(Debug, Clone)]
pub struct Model {
    case: Case,
    kind: AeroKind,
    section: Section,
    plunge_length: f64,
}

impl Model {
    /// Build the model of a case (validated again here).
    pub fn new(case: &Case) -> Result<Self> {
        case.validate()?;
        let plunge_length = match case.conventions.plunge_length {
            PlungeLength::Semichord => 0.5 * case.structure.chord_m,
            PlungeLength::Chord => case.structure.chord_m,
        };
        Ok(Self {
            // With its polar read and prepared (issue 12).
            case: aero::polar_bl::prepared_case(case)?,
            kind: case.aero.model,
            section: Section::from_case(case),
            plunge_length,
        })
    }

    /// The same model with another aerodynamic model.
    pub fn with_aero(mut self, kind: AeroKind) -> Self {
        self.kind = kind;
        self
    }

    /// The aerodynamic model in use.
    pub fn aero_kind(&self) -> AeroKind {
        self.kind
    }

    /// The case the model was built from.
    pub fn case(&self) -> &Case {
        &self.case
    }

    /// The structure in the form of Eq. 1 at zero preset ([`Section::at_preset`] gives it at
    /// another preset; it differs only for A8 `preset-loaded`).
    pub fn section(&self) -> &Section {
        &self.section
    }

    /// `b w_t` (m/s), the reference speed of the reduced velocity.
    pub fn b_omega_pitch(&self) -> f64 {
        self.section.semichord() * self.section.omega_pitch
    }

    /// Airspeed (m/s) for a reduced velocity `U / (b w_t)`.
    pub fn speed_from_reduced_velocity(&self, v: f64) -> f64 {
        v * self.b_omega_pitch()
    }

    fn bl_options(&self) -> BlOptions {
        let c = &self.case.conventions;
        BlOptions {
            variant: match self.kind {
                AeroKind::BlAttached => BlVariant::Attached,
                _ => BlVariant::Full,
            },
            vortex_lift: c.vortex_lift,
            tau_v_reset: c.tau_v_reset,
            alpha_rate: c.alpha_rate,
            lift_ct_plus: c.lift_tangential == LiftTangential::Standard,
        }
    }

    fn check_speed(&self, speed: f64) -> Result<()> {
        if !(speed.is_finite() && speed > 0.0) {
            return Err(Error::invalid(
                "speed",
                format!("airspeed must be > 0 m/s, got {}", error::num(speed)),
            ));
        }
        let a = self.case.flow.speed_of_sound_m_s;
        if speed >= 0.7 * a {
            return Err(Error::invalid(
                "speed",
                format!(
                    "airspeed {} m/s is above Mach 0.7 (speed of sound {} m/s)",
                    error::num(speed),
                    error::num(a)
                ),
            ));
        }
        bounds::check("speed", speed)
    }

    /// The aeroelastic system at airspeed `speed` (m/s) and preset `preset_deg` (deg).
    ///
    /// Fails for `theodorsen`, which is a frequency-domain model (flutter search only).
    pub fn system(&self, speed: f64, preset_deg: f64) -> Result<System<AnyAero>> {
        let td = self.time_domain()?;
        self.check_speed(speed)?;
        check_preset(preset_deg)?;
        Ok(self.system_with(td, speed, preset_deg))
    }

    fn time_domain(&self) -> Result<TimeDomain> {
        match self.kind {
            AeroKind::Bl | AeroKind::BlAttached if self.prepared_airfoil().is_some() => {
                Ok(TimeDomain::BlPolar)
            }
            AeroKind::Bl | AeroKind::BlAttached => Ok(TimeDomain::Bl),
            AeroKind::UaBlGonzalez => self.ua_time_domain(aero::openfast_ua::UaVariant::Gonzalez),
            AeroKind::UaBlMinnemaPierce => {
                self.ua_time_domain(aero::openfast_ua::UaVariant::MinnemaPierce)
            }
            AeroKind::Wagner => Ok(TimeDomain::Wagner),
            AeroKind::QuasiSteady => Ok(TimeDomain::QuasiSteady),
            AeroKind::Theodorsen => Err(Error::invalid(
                "aero.model",
                "`theodorsen` is a frequency-domain model: it is available for the flutter \
                 search only (p-k method); use `wagner` (its time-domain counterpart) to \
                 simulate, sweep or compute eigenvalues",
            )),
        }
    }

    /// The Beddoes–Leishman model of this case (with the variant of [`Model::aero_kind`] if that
    /// is a BL variant, else the full model) prepared for airspeed `speed` (m/s).
    pub fn beddoes_leishman(&self, speed: f64) -> Result<BeddoesLeishman> {
        self.check_speed(speed)?;
        Ok(self.bl_at(speed))
    }

    fn bl_at(&self, speed: f64) -> BeddoesLeishman {
        BeddoesLeishman::new(
            &self.case.aero.beddoes_leishman,
            self.bl_options(),
            speed,
            self.case.flow.speed_of_sound_m_s,
            self.section.chord,
            self.section.x_ea,
        )
    }

    /// The aerodynamic model of [`Model::aero_kind`] prepared for airspeed `speed` (m/s), with
    /// the case's chord, speed of sound and elastic axis (for models without structure, e.g.
    /// [`driver::run_pitching`]).
    pub fn aero(&self, speed: f64) -> Result<AnyAero> {
        self.check_speed(speed)?;
        Ok(self.aero_at(self.time_domain()?, speed))
    }

    /// Pitching-motion driver (aerodynamic model alone, no structure) at Mach `mach`: airspeed
    /// `U = M a` with the case's speed of sound `a`, chord from `[structure]`.
    pub fn pitching(
        &self,
        mach: f64,
        motion: &driver::PitchingMotion,
        opt: &driver::DriverOptions,
    ) -> Result<driver::PitchingCycle> {
        if !(mach.is_finite() && mach > 0.0 && mach < 0.7) {
            return Err(Error::invalid(
                "mach",
                format!("must be in (0, 0.7) (subsonic BL indicial model), got {mach}"),
            ));
        }
        let aero = self.aero(mach * self.case.flow.speed_of_sound_m_s)?;
        driver::run_pitching(&aero, self.section.chord, motion, opt)
    }

    fn ua_time_domain(&self, v: aero::openfast_ua::UaVariant) -> Result<TimeDomain> {
        self.check_ua(v)?;
        Ok(TimeDomain::Ua(v))
    }

    fn aero_at(&self, td: TimeDomain, speed: f64) -> AnyAero {
        let (c, x_ea, l) = (self.section.chord, self.section.x_ea, self.plunge_length);
        match td {
            TimeDomain::Bl => AnyAero::Bl(self.bl_at(speed)),
            TimeDomain::BlPolar => match self.polar_bl_at(speed) {
                Some(m) => AnyAero::BlPolar(m),
                None => AnyAero::Bl(self.bl_at(speed)),
            },
            TimeDomain::Ua(v) => match self.ua_at(v, speed) {
                Some(m) => AnyAero::Ua(m),
                None => AnyAero::QuasiSteady(QuasiSteady::new(speed, c, x_ea, l)),
            },
            TimeDomain::Wagner => AnyAero::Wagner(Wagner::new(speed, c, x_ea, l)),
            TimeDomain::QuasiSteady => AnyAero::QuasiSteady(QuasiSteady::new(speed, c, x_ea, l)),
        }
    }

    fn system_with(&self, td: TimeDomain, speed: f64, preset_deg: f64) -> System<AnyAero> {
        System {
            section: self.section.at_preset(preset_deg.to_radians()),
            aero: self.aero_at(td, speed),
            speed,
            preset: preset_deg.to_radians(),
            plunge_length: self.plunge_length,
        }
    }

    /// The section linearised for the p-k method at airspeed `speed` (m/s) and preset
    /// `preset_deg` (deg), with Theodorsen's `C(k)`: spring slopes at the static equilibrium
    /// (found with the quasi-steady model, whose static loads are Theodorsen's, `C(0) = 1`).
    pub fn pk_section(&self, speed: f64, preset_deg: f64) -> Result<PkSection> {
        let sys = self.system_with(TimeDomain::QuasiSteady, speed, preset_deg);
        let eq = stability::equilibrium(&sys, None)?;
        let s = &sys.section;
        Ok(PkSection {
            mass: s.mass,
            damping: s.damping,
            stiffness: [
                [s.k_plunge * s.plunge_law.slope(eq.state[0]), 0.0],
                [0.0, s.k_pitch * s.pitch_spring_slope(eq.state[1])],
            ],
            mu: s.mu,
            semichord: s.semichord(),
            plunge_length: self.plunge_length,
            a: 2.0 * s.x_ea - 1.0,
            lift_deficiency: LiftDeficiency::Theodorsen,
        })
    }

    /// Simulation options from the case's `[simulation]` table.
    pub fn sim_options(&self) -> SimOptions {
        let s = &self.case.simulation;
        let l_mm = self.plunge_length * 1e3;
        SimOptions {
            dt: s.dt_s,
            duration: s.duration_s,
            sample_dt: s.sample_dt_s.unwrap_or(s.dt_s),
            output_every: s.output_every,
            settle_fraction: s.settle_fraction,
            initial: Initial {
                hb: s.initial.plunge_mm / l_mm,
                tb: s.initial.pitch_deg.to_radians(),
                hbd: s.initial.plunge_rate_mm_s / l_mm,
                tbd: s.initial.pitch_rate_deg_s.to_radians(),
            },
            ..SimOptions::default()
        }
    }

    /// The case's simulation options with the duration (s) and time step (s) replaced where
    /// given, validated by [`budget::run_options`] (the one check of the CLI's `--duration` /
    /// `--dt` and Python's `duration_s` / `dt_s`).
    pub fn run_options(&self, duration: Option<f64>, dt: Option<f64>) -> Result<SimOptions> {
        budget::run_options(self.sim_options(), duration, dt)
    }

    /// Time simulation at `speed` (m/s) and `preset_deg` (deg).
    pub fn simulate(&self, speed: f64, preset_deg: f64, opt: &SimOptions) -> Result<Simulation> {
        budget::check_run(opt)?;
        self.check_speed(speed)?;
        check_preset(preset_deg)?;
        self.check_resolution(speed, opt)?;
        interrupt::check()?;
        let sys = self.system(speed, preset_deg)?;
        let sim = integrate::simulate(&sys, opt);
        interrupt::check()?;
        Ok(sim)
    }

    /// The largest time step (s) the model resolves at airspeed `speed` (m/s), and the time
    /// constant that sets it (`docs/reliability.md`, "Time-step bound"):
    ///
    /// - the structure: a twentieth of the shortest in-vacuo period, `2 pi / (20 w_max)`;
    /// - the 12-state BL model: `0.6 T_p b / U`, 0.6 of its fastest nonlinear lag (the
    ///   leading-edge pressure lag `T_p`, in semichords, made dimensional at `U`). The
    ///   convergence study of `docs/model.md` admits 8 ms at 15.5–17 m/s on the paper's case
    ///   (`0.6 T_p b/U` = 7.5–8.2 ms) and fails at 16 ms; 10 ms at 14 m/s (bound 9.1 ms)
    ///   gives a wrong class.
    ///
    /// The discrete-time UnsteadyAero models step on their own grid and only get the
    /// structural bound.
    pub fn max_time_step(&self, speed: f64) -> (f64, String) {
        let s = &self.case.structure;
        let w = s.pitch_frequency_rad_s.max(s.plunge_frequency_rad_s);
        let mut best = (
            2.0 * std::f64::consts::PI / (20.0 * w),
            format!(
                "a twentieth of the shortest structural period 2 pi / w = {} s",
                error::num(2.0 * std::f64::consts::PI / w)
            ),
        );
        if self.kind == AeroKind::Bl {
            let tp = self.case.aero.beddoes_leishman.tp;
            let b = 0.5 * s.chord_m;
            let h = 0.6 * tp * b / speed;
            if h < best.0 {
                best = (
                    h,
                    format!(
                        "0.6 T_p b / U: 0.6 of the leading-edge pressure lag T_p = {} semichords \
                         at U = {} m/s",
                        error::num(tp),
                        error::num(speed)
                    ),
                );
            }
        }
        best
    }

    /// Refuse a time step or output interval the model cannot resolve at `speed`
    /// ([`Model::max_time_step`]), and a summary window with fewer than 100 samples.
    pub fn check_resolution(&self, speed: f64, opt: &SimOptions) -> Result<()> {
        let (h, why) = self.max_time_step(speed);
        if opt.dt > h {
            return Err(Error::invalid(
                "dt",
                format!(
                    "{} s is larger than the largest step the model resolves here, {} s ({why}); \
                     use a step <= {} s",
                    error::num(opt.dt),
                    error::num(h),
                    error::num(h)
                ),
            ));
        }
        let w = self
            .case
            .structure
            .pitch_frequency_rad_s
            .max(self.case.structure.plunge_frequency_rad_s);
        let period = 2.0 * std::f64::consts::PI / w;
        if opt.sample_dt > period / 20.0 {
            return Err(Error::invalid(
                "sample_dt",
                format!(
                    "{} s leaves fewer than 20 samples per structural period ({} s)",
                    error::num(opt.sample_dt),
                    error::num(period)
                ),
            ));
        }
        let n = opt.duration * opt.settle_fraction / opt.sample_dt;
        if n < 100.0 {
            return Err(Error::invalid(
                "duration",
                format!(
                    "the summary window ({} s x settle fraction {}) holds only {} samples at \
                     sample_dt = {} s; at least 100 are needed",
                    error::num(opt.duration),
                    error::num(opt.settle_fraction),
                    n.floor(),
                    error::num(opt.sample_dt)
                ),
            ));
        }
        Ok(())
    }

    /// The flat summary record of a simulation run by this model.
    pub fn simulation_record(
        &self,
        speed: f64,
        preset_deg: f64,
        opt: &SimOptions,
        sim: &Simulation,
    ) -> SimulationRecord {
        let s = &sim.summary;
        SimulationRecord {
            speed_m_s: speed,
            reduced_velocity: speed / self.b_omega_pitch(),
            preset_deg,
            aero: self.kind.as_str(),
            dt_s: opt.dt,
            duration_s: opt.duration,
            simulated_s: sim.steps as f64 * opt.dt,
            response: s.response.as_str(),
            pitch_pp_deg: s.pitch_pp_deg,
            pitch_mean_deg: s.pitch_mean_deg,
            pitch_max_deg: s.pitch_max_deg,
            pitch_min_deg: s.pitch_min_deg,
            plunge_pp_mm: s.plunge_pp_mm,
            plunge_mean_mm: s.plunge_mean_mm,
            plunge_max_mm: s.plunge_max_mm,
            plunge_min_mm: s.plunge_min_mm,
            frequency_hz: s.frequency_hz,
            growth_rate_per_s: s.growth_rate_per_s,
            cycles: s.cycles,
            window_s: s.window_s,
        }
    }

    /// Linear stability at the static equilibrium.
    pub fn stability(&self, speed: f64, preset_deg: f64) -> Result<Stability> {
        self.require_continuous("the eigenvalue analysis (stability)")?;
        stability::stability(&self.system(speed, preset_deg)?)
    }

    /// V-g / V-f diagram ([`vg`]): the oscillatory modes at the static equilibrium of each
    /// airspeed of `speeds` (m/s, strictly ascending, at most [`vg::MAX_SPEEDS`]), tracked
    /// by eigenvector continuity, with the flutter search of [`Model::flutter`] at the preset.
    pub fn stability_sweep(&self, speeds: &[f64], preset_deg: f64) -> Result<vg::VgRecord> {
        self.require_continuous("the eigenvalue analysis (stability)")?;
        vg::check_speeds(speeds)?;
        for &u in speeds {
            self.check_speed(u)?;
        }
        check_preset(preset_deg)?;
        let td = self.time_domain()?;
        let make = |u: f64| self.system_with(td, u, preset_deg);
        let (points, modes) = vg::sweep(&make, speeds)?;
        let flutter = self.flutter(preset_deg)?.record();
        let flutter_mode = flutter
            .flutter_speed_m_s
            .and_then(|u| vg::crossing_mode(&modes, u));
        Ok(vg::VgRecord {
            aero: self.kind.as_str(),
            preset_deg,
            points,
            modes,
            flutter,
            flutter_mode,
        })
    }

    /// Flutter-search options from the case's `[flutter]` table.
    pub fn flutter_options(&self) -> FlutterOptions {
        let f = &self.case.flutter;
        FlutterOptions {
            speed_min: f.speed_min_m_s,
            speed_max: f.speed_max_m_s,
            speed_step: f.speed_step_m_s,
            tolerance: f.tolerance_m_s,
            kink_tolerance: f.kink_tolerance_m_s,
        }
    }

    /// `flutter --json`: the flutter search at each preset (deg), in order.
    pub fn flutter_records(&self, presets_deg: &[f64]) -> Result<FlutterRecords> {
        let results = presets_deg
            .iter()
            .map(|&p| self.flutter(p).map(|r| r.record()))
            .collect::<Result<Vec<_>>>()?;
        Ok(FlutterRecords { results })
    }

    /// Check a sweep before running it: at least one airspeed, preset and branch; every
    /// airspeed finite, > 0 and below Mach 0.7; every preset within (-90, 90) deg; the run
    /// settings and the total work within [`budget`].
    pub fn check_sweep(&self, opt: &SweepOptions) -> Result<()> {
        if opt.speeds.is_empty() {
            return Err(Error::invalid("speeds", "give at least one airspeed"));
        }
        if opt.presets.is_empty() {
            return Err(Error::invalid("presets", "give at least one preset"));
        }
        if opt.branches.is_empty() {
            return Err(Error::invalid(
                "branches",
                "give at least one branch (up, down or fresh)",
            ));
        }
        for (i, &u) in opt.speeds.iter().enumerate() {
            if !(u.is_finite() && u > 0.0) {
                return Err(Error::invalid(
                    "speeds",
                    format!("airspeeds must be finite and > 0 m/s, got speeds[{i}] = {u}"),
                ));
            }
            self.check_speed(u)?;
        }
        for &p in &opt.presets {
            check_preset(p)?;
        }
        self.time_domain()?;
        let runs = opt.speeds.len() * opt.presets.len() * opt.branches.len();
        budget::check_command("sweep", runs, &opt.sim)?;
        match opt.speeds.iter().max_by(|a, b| a.total_cmp(b)) {
            Some(&u) => self.check_resolution(u, &opt.sim),
            None => Ok(()),
        }
    }

    /// Bifurcation diagram(s) ([`sweep::sweep`]) after [`Model::check_sweep`]; `tick` is called
    /// once per simulated point.
    pub fn sweep(&self, opt: &SweepOptions, tick: &(dyn Fn() + Sync)) -> Result<Vec<SweepPoint>> {
        self.check_sweep(opt)?;
        sweep::sweep(self, opt, tick)
    }

    /// `sweep --json`: the bifurcation diagram as a record.
    pub fn sweep_record(
        &self,
        opt: &SweepOptions,
        tick: &(dyn Fn() + Sync),
    ) -> Result<SweepRecord> {
        Ok(SweepRecord {
            aero: self.kind.as_str(),
            points: self.sweep(opt, tick)?,
        })
    }

    /// `pitching --json`: the converged cycle of [`Model::pitching`] and its record, with the
    /// comparison against `frame` if given.
    pub fn pitching_record(
        &self,
        mach: f64,
        motion: &driver::PitchingMotion,
        opt: &driver::DriverOptions,
        frame: Option<&MeasuredFrame>,
    ) -> Result<(driver::PitchingCycle, PitchingRecord)> {
        let cycle = self.pitching(mach, motion, opt)?;
        let cmp = frame.map(|f| measured::compare(&cycle, f));
        let record = PitchingRecord::new(self.kind.as_str(), mach, &cycle, cmp);
        Ok((cycle, record))
    }

    /// The reproduction of dos Santos et al. (2017) on this model's case ([`paper::reproduce`]).
    pub fn reproduce(
        &self,
        settings: &paper::Settings,
        progress: &dyn paper::Progress,
    ) -> Result<paper::Reproduction> {
        paper::reproduce(self, settings, progress)
    }

    /// Flutter speed at preset `preset_deg` (deg) with the case's search settings.
    pub fn flutter(&self, preset_deg: f64) -> Result<FlutterReport> {
        self.flutter_with(preset_deg, &self.flutter_options())
    }

    /// Flutter speed at preset `preset_deg` (deg) with explicit search settings.
    pub fn flutter_with(&self, preset_deg: f64, opt: &FlutterOptions) -> Result<FlutterReport> {
        self.require_continuous("the linear flutter search")?;
        self.check_speed(opt.speed_max)?;
        self.check_speed(opt.speed_min)?;
        check_preset(preset_deg)?;
        let outcome = if self.kind == AeroKind::Theodorsen {
            let make = |u: f64| self.pk_section(u, preset_deg);
            aero::theodorsen::pk_flutter(&make, opt)?
        } else {
            let td = self.time_domain()?;
            let make = |u: f64| self.system_with(td, u, preset_deg);
            stability::flutter_speed(&make, opt)?
        };
        Ok(FlutterReport {
            preset_deg,
            aero: self.kind.as_str(),
            outcome,
            b_omega_pitch_m_s: self.b_omega_pitch(),
        })
    }
}

/// A preset (deg) must be finite and within (-90, 90) deg.
fn check_preset(preset_deg: f64) -> Result<()> {
    if !(preset_deg.is_finite() && preset_deg.abs() < 90.0) {
        return Err(Error::invalid(
            "preset",
            format!(
                "preset must be within (-90, 90) deg, got {}",
                error::num(preset_deg)
            ),
        ));
    }
    bounds::check("preset", preset_deg)
}

/// The time-domain aerodynamic model families.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum TimeDomain {
    Bl,
    BlPolar,
    Ua(aero::openfast_ua::UaVariant),
    Wagner,
    QuasiSteady,
}

/// The Rust blocks of the repository's README, compiled and run as doc tests (so that the
/// README's example cannot rot); exists only under `cargo test --doc`.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;
