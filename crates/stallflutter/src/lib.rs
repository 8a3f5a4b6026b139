//! # stallflutter
//!
//! Nonlinear aeroelastic analysis of airfoil sections: a 2-DOF pitch–plunge typical section
//! with nonlinear springs and a preset incidence, coupled to the 12-state Beddoes–Leishman
//! dynamic-stall model, after dos Santos, Pereira & Marques (2017), *J. Fluids Struct.* 74,
//! 19–34. Time simulation, static equilibrium, eigenvalue stability and flutter speed.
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
pub mod case;
pub mod continuation;
pub mod driver;
pub mod error;
pub mod integrate;
pub mod measured;
pub mod response;
pub mod stability;
pub mod structure;
pub mod sweep;
pub mod system;
pub mod ua_driver;

pub use case::{AeroKind, Case};
pub use error::{Error, Result};

use aero::beddoes_leishman::{BeddoesLeishman, BlOptions, BlVariant};
use aero::potential::{QuasiSteady, Wagner};
use aero::theodorsen::{LiftDeficiency, PkSection};
use aero::AnyAero;
use case::{DampingScaling, LiftTangential, PlungeLength, PlungeStiffness};
use integrate::{Initial, SimOptions, Simulation};
use serde::Serialize;
use stability::{Flutter, FlutterOptions, Stability};
use structure::Section;
use system::System;

/// A validated case turned into the model's equations.
#[derive(Debug, Clone)]
pub struct Model {
    case: Case,
    kind: AeroKind,
    section: Section,
    plunge_length: f64,
}

/// Result of a flutter search for one preset.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlutterReport {
    /// Preset angle (deg).
    pub preset_deg: f64,
    /// Aerodynamic model used.
    pub aero: &'static str,
    /// Outcome.
    pub outcome: Flutter,
    /// Reference for the reduced velocity: `b w_t` (m/s).
    pub b_omega_pitch_m_s: f64,
}

/// The flat, documented record of one flutter search (the CLI's and Python's JSON result).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlutterRecord {
    /// Preset angle (deg).
    pub preset_deg: f64,
    /// Aerodynamic model.
    pub aero: &'static str,
    /// `flutter`, `non-smooth` or `none`.
    pub status: &'static str,
    /// Flutter speed (m/s); `None` unless `status == "flutter"`.
    pub flutter_speed_m_s: Option<f64>,
    /// Reduced flutter velocity `U / (b w_t)`.
    pub reduced_velocity: Option<f64>,
    /// Flutter frequency (Hz).
    pub frequency_hz: Option<f64>,
    /// Explanation for `non-smooth` and `none`.
    pub note: String,
    /// The full outcome.
    pub detail: Flutter,
}

/// The flat, documented summary of one simulation (the CLI's and Python's JSON summary).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimulationRecord {
    /// Airspeed (m/s).
    pub speed_m_s: f64,
    /// Reduced velocity `U / (b w_t)`.
    pub reduced_velocity: f64,
    /// Preset (deg).
    pub preset_deg: f64,
    /// Aerodynamic model.
    pub aero: &'static str,
    /// Time step (s).
    pub dt_s: f64,
    /// Requested duration (s).
    pub duration_s: f64,
    /// Simulated time (s); shorter than `duration_s` if the run diverged.
    pub simulated_s: f64,
    /// Response class.
    pub response: &'static str,
    /// Peak-to-peak structural pitch (deg).
    pub pitch_pp_deg: f64,
    /// Mean structural pitch (deg).
    pub pitch_mean_deg: f64,
    /// Maximum structural pitch (deg).
    pub pitch_max_deg: f64,
    /// Minimum structural pitch (deg).
    pub pitch_min_deg: f64,
    /// Peak-to-peak plunge (mm).
    pub plunge_pp_mm: f64,
    /// Mean plunge (mm).
    pub plunge_mean_mm: f64,
    /// Maximum plunge (mm).
    pub plunge_max_mm: f64,
    /// Minimum plunge (mm).
    pub plunge_min_mm: f64,
    /// Dominant frequency (Hz).
    pub frequency_hz: Option<f64>,
    /// Envelope growth rate (1/s).
    pub growth_rate_per_s: Option<f64>,
    /// Cycles in the summary window.
    pub cycles: usize,
    /// Summary window (s).
    pub window_s: [f64; 2],
}

impl FlutterReport {
    /// The flat record of this report.
    pub fn record(&self) -> FlutterRecord {
        let (status, note) = match &self.outcome {
            Flutter::Flutter { .. } => ("flutter", String::new()),
            Flutter::NonSmooth { reasons, .. } => ("non-smooth", reasons.join("; ")),
            Flutter::None { speed_max_m_s } => (
                "none",
                format!("no complex pair crosses below {speed_max_m_s} m/s"),
            ),
        };
        FlutterRecord {
            preset_deg: self.preset_deg,
            aero: self.aero,
            status,
            flutter_speed_m_s: self.speed_m_s(),
            reduced_velocity: self.reduced_velocity(),
            frequency_hz: self.frequency_hz(),
            note,
            detail: self.outcome.clone(),
        }
    }

    /// Flutter speed (m/s) if the crossing is smooth.
    pub fn speed_m_s(&self) -> Option<f64> {
        match self.outcome {
            Flutter::Flutter { speed_m_s, .. } => Some(speed_m_s),
            _ => None,
        }
    }

    /// Flutter frequency (Hz) if the crossing is smooth.
    pub fn frequency_hz(&self) -> Option<f64> {
        match self.outcome {
            Flutter::Flutter { frequency_hz, .. } => Some(frequency_hz),
            _ => None,
        }
    }

    /// Reduced flutter velocity `U / (b w_t)`.
    pub fn reduced_velocity(&self) -> Option<f64> {
        self.speed_m_s().map(|u| u / self.b_omega_pitch_m_s)
    }
}

impl Model {
    /// Build the model of a case (validated again here).
    pub fn new(case: &Case) -> Result<Self> {
        case.validate()?;
        let s = &case.structure;
        let conv = &case.conventions;
        let chord = s.chord_m;
        let b = 0.5 * chord;
        let mu = 4.0 * s.airfoil_mass_kg
            / (std::f64::consts::PI * case.flow.density_kg_m3 * chord * chord);
        let mu_e = s.total_mass_kg / s.airfoil_mass_kg;
        let r2 = s.radius_of_gyration * s.radius_of_gyration;
        let mass = [[mu_e, s.cg_offset], [s.cg_offset, r2]];
        let det = mass[0][0] * mass[1][1] - mass[0][1] * mass[1][0];
        let mass_inv = [
            [mass[1][1] / det, -mass[0][1] / det],
            [-mass[1][0] / det, mass[0][0] / det],
        ];
        let d = s.damping;
        let damping = match conv.damping {
            DampingScaling::AsPrinted => d,
            DampingScaling::PerAirfoilMass => d.map(|r| r.map(|v| v / s.airfoil_mass_kg)),
            DampingScaling::PerTotalMass => d.map(|r| r.map(|v| v / s.total_mass_kg)),
            DampingScaling::DimensionalSi => {
                let ma = s.airfoil_mass_kg;
                [
                    [d[0][0] / ma, d[0][1] / (ma * b)],
                    [d[1][0] / (ma * b), d[1][1] / (ma * b * b)],
                ]
            }
        };
        let wh2 = s.plunge_frequency_rad_s.powi(2);
        let k_plunge = match conv.plunge_stiffness {
            PlungeStiffness::AsPrinted => wh2,
            PlungeStiffness::TotalMass => mu_e * wh2,
        };
        let section = Section {
            chord,
            mu,
            mass,
            mass_inv,
            damping,
            k_plunge,
            k_pitch: r2 * s.pitch_frequency_rad_s.powi(2),
            plunge_law: s.plunge_spring.clone(),
            pitch_law: s.pitch_spring.clone(),
            x_ea: s.elastic_axis,
            omega_pitch: s.pitch_frequency_rad_s,
        };
        let plunge_length = match conv.plunge_length {
            PlungeLength::Semichord => b,
            PlungeLength::Chord => chord,
        };
        Ok(Self {
            // With its polar read and prepared (issue 12).
            case: aero::polar_bl::prepared_case(case)?,
            kind: case.aero.model,
            section,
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

    /// The structure in the form of Eq. 1.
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
                format!("airspeed must be > 0 m/s, got {speed}"),
            ));
        }
        let a = self.case.flow.speed_of_sound_m_s;
        if speed >= 0.7 * a {
            return Err(Error::invalid(
                "speed",
                format!("airspeed {speed} m/s is above Mach 0.7 (speed of sound {a} m/s)"),
            ));
        }
        Ok(())
    }

    /// The aeroelastic system at airspeed `speed` (m/s) and preset `preset_deg` (deg).
    ///
    /// Fails for `theodorsen`, which is a frequency-domain model (flutter search only).
    pub fn system(&self, speed: f64, preset_deg: f64) -> Result<System<AnyAero>> {
        let td = self.time_domain()?;
        self.check_speed(speed)?;
        if !(preset_deg.is_finite() && preset_deg.abs() < 90.0) {
            return Err(Error::invalid(
                "preset",
                format!("preset must be within (-90, 90) deg, got {preset_deg}"),
            ));
        }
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
            section: self.section.clone(),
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
        let s = &self.section;
        let sys = self.system_with(TimeDomain::QuasiSteady, speed, preset_deg);
        let eq = stability::equilibrium(&sys, None)?;
        Ok(PkSection {
            mass: s.mass,
            damping: s.damping,
            stiffness: [
                [s.k_plunge * s.plunge_law.slope(eq.state[0]), 0.0],
                [0.0, s.k_pitch * s.pitch_law.slope(eq.state[1])],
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

    /// Time simulation at `speed` (m/s) and `preset_deg` (deg).
    pub fn simulate(&self, speed: f64, preset_deg: f64, opt: &SimOptions) -> Result<Simulation> {
        if !(opt.dt.is_finite()
            && opt.dt > 0.0
            && opt.duration.is_finite()
            && opt.duration >= opt.dt)
        {
            return Err(Error::invalid(
                "dt",
                format!(
                    "need 0 < dt <= duration, got dt = {} s, duration = {} s",
                    opt.dt, opt.duration
                ),
            ));
        }
        if opt.duration / opt.dt > 1e8 {
            return Err(Error::invalid("dt", "more than 1e8 steps requested"));
        }
        if !(opt.sample_dt.is_finite()
            && opt.sample_dt > 0.0
            && opt.duration / opt.sample_dt <= 1e8)
        {
            return Err(Error::invalid(
                "sample_dt",
                format!(
                    "need sample_dt > 0 s and at most 1e8 samples, got sample_dt = {} s",
                    opt.sample_dt
                ),
            ));
        }
        let sys = self.system(speed, preset_deg)?;
        Ok(integrate::simulate(&sys, opt))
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

    /// Flutter speed at preset `preset_deg` (deg) with the case's search settings.
    pub fn flutter(&self, preset_deg: f64) -> Result<FlutterReport> {
        self.flutter_with(preset_deg, &self.flutter_options())
    }

    /// Flutter speed at preset `preset_deg` (deg) with explicit search settings.
    pub fn flutter_with(&self, preset_deg: f64, opt: &FlutterOptions) -> Result<FlutterReport> {
        self.require_continuous("the linear flutter search")?;
        self.check_speed(opt.speed_max)?;
        self.check_speed(opt.speed_min)?;
        if !(preset_deg.is_finite() && preset_deg.abs() < 90.0) {
            return Err(Error::invalid(
                "preset",
                format!("preset must be within (-90, 90) deg, got {preset_deg}"),
            ));
        }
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

/// The time-domain aerodynamic model families.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum TimeDomain {
    Bl,
    BlPolar,
    Ua(aero::openfast_ua::UaVariant),
    Wagner,
    QuasiSteady,
}
