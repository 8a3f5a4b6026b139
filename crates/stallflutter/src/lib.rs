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
pub mod error;
pub mod integrate;
pub mod response;
pub mod stability;
pub mod structure;
pub mod system;

pub use case::{AeroKind, Case};
pub use error::{Error, Result};

use aero::beddoes_leishman::{BeddoesLeishman, BlOptions, BlVariant};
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

impl FlutterReport {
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
            case: case.clone(),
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
                AeroKind::Bl => BlVariant::Full,
                AeroKind::BlAttached => BlVariant::Attached,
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
    pub fn system(&self, speed: f64, preset_deg: f64) -> Result<System<BeddoesLeishman>> {
        self.check_speed(speed)?;
        if !(preset_deg.is_finite() && preset_deg.abs() < 90.0) {
            return Err(Error::invalid(
                "preset",
                format!("preset must be within (-90, 90) deg, got {preset_deg}"),
            ));
        }
        Ok(self.system_unchecked(speed, preset_deg))
    }

    fn system_unchecked(&self, speed: f64, preset_deg: f64) -> System<BeddoesLeishman> {
        let aero = BeddoesLeishman::new(
            &self.case.aero.beddoes_leishman,
            self.bl_options(),
            speed,
            self.case.flow.speed_of_sound_m_s,
            self.section.chord,
            self.section.x_ea,
        );
        System {
            section: self.section.clone(),
            aero,
            speed,
            preset: preset_deg.to_radians(),
            plunge_length: self.plunge_length,
        }
    }

    /// Simulation options from the case's `[simulation]` table.
    pub fn sim_options(&self) -> SimOptions {
        let s = &self.case.simulation;
        let l_mm = self.plunge_length * 1e3;
        SimOptions {
            dt: s.dt_s,
            duration: s.duration_s,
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
        let sys = self.system(speed, preset_deg)?;
        Ok(integrate::simulate(&sys, opt))
    }

    /// Linear stability at the static equilibrium.
    pub fn stability(&self, speed: f64, preset_deg: f64) -> Result<Stability> {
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
        self.check_speed(opt.speed_max)?;
        self.system(opt.speed_min, preset_deg)?;
        let make = |u: f64| self.system_unchecked(u, preset_deg);
        let outcome = stability::flutter_speed(&make, opt)?;
        Ok(FlutterReport {
            preset_deg,
            aero: self.kind.as_str(),
            outcome,
            b_omega_pitch_m_s: self.b_omega_pitch(),
        })
    }
}
