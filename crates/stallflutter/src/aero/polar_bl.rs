//! The 12-state Beddoes–Leishman model on a tabulated airfoil (`[aero.polar]` with `bl` or
//! `bl-attached`), and the preparation of a case's polar for every model that uses one.
//!
//! # Parameters
//!
//! With `parameters = "polar"` (the default) the values a polar determines replace those of
//! `[aero.beddoes_leishman]`: from the classic fit ([`super::polar::fit_classic`]) `alpha0`,
//! `Cn_alpha`, `alpha1`, `S1`, `S2`, `K0..K2` (with `m = 2`) and `Cm0`; from the polar's UA
//! block `Cn1` (the fit's estimate if the file leaves it to a default), `T_p`, `T_f0`, `T_V0`,
//! `T_VL`, `A1`, `A2`, `b1`, `b2`. The other constants (`eta`, `d_alpha1`, `A3`, `A4`,
//! `b3..b5`, `x_ac`) stay those of `[aero.beddoes_leishman]`. With `parameters = "case"` every
//! constant is the case's and `alpha0` is `alpha0_deg` (default 0).
//!
//! # Separation
//!
//! `separation = "table"` (default): `f(alpha)` and the moment's centre of pressure from the
//! table ([`super::polar::TableSeparation`]); `"fit"`: the Kirchhoff law with the fitted (or
//! the case's) `alpha1, S1, S2, K0..K2`.
//!
//! # Zero-lift angle
//!
//! The paper's model is written for a symmetric airfoil. For `alpha0 != 0` the model
//! ([`PolarBl`]) runs on `alpha - alpha0`: its circulatory loads are then those of
//! `Cn_alpha (alpha_E - alpha0)`, the non-circulatory ones are unchanged (they depend on rates
//! only), the sign test of the vortex phase reads `(alpha - alpha0) alpha'`, the chord force is
//! `eta Cn_alpha sqrt(f) (alpha_E - alpha0) alpha_E` (the first-order form of
//! `Cn_c tan(alpha_E) sqrt(f) eta`; the paper's `eta Cn_alpha sqrt(f) alpha_E^2` for
//! `alpha0 = 0`), and the lift is projected with the true angle,
//! `Cl = Cn cos(alpha) + Ct sin(alpha)`.

use super::beddoes_leishman::{BeddoesLeishman, BlMode, BlParams};
use super::polar::{fit_classic, ClassicFit, Polar, PolarView, TableSeparation};
use super::{AeroDiagnostics, AeroInput, AeroLoads, AeroModel, Branch};
use crate::case::{Case, ParameterSource, Separation};
use crate::{Error, Result};
use std::path::Path;
use std::sync::Arc;

/// A case's polar prepared for the models: the polar at the case's Reynolds number, its fit,
/// the resolved BL parameters and the table-driven separation law.
#[derive(Debug, Clone, PartialEq)]
pub struct PreparedAirfoil {
    /// The polar at the case's Reynolds number.
    pub view: PolarView,
    /// The classic fit of the polar.
    pub fit: ClassicFit,
    /// The BL parameters used by `bl` and `bl-attached`.
    pub params: BlParams,
    /// Zero-lift angle (rad) of the BL models.
    pub alpha0: f64,
    /// The table-driven separation law (`separation = "table"`).
    pub table: Option<Arc<TableSeparation>>,
    /// Whether the UnsteadyAero models use the Cm column.
    pub use_cm: bool,
}

/// Read the case's polar if it has one and was not read yet: `file` relative to `base` (the
/// case file's folder; `None` = as given).
pub fn load_polar(case: &mut Case, base: Option<&Path>) -> Result<()> {
    if let Some(pc) = case.aero.polar.as_mut() {
        if pc.data.is_none() {
            let p = match base {
                Some(b) => b.join(&pc.file),
                None => Path::new(&pc.file).to_path_buf(),
            };
            let polar = Polar::from_file(&p).map_err(|e| match e {
                Error::Invalid { reason, .. } => Error::invalid("aero.polar.file", reason),
                o => o,
            })?;
            pc.file = p.display().to_string();
            pc.data = Some(Arc::new(polar));
        }
    }
    Ok(())
}

/// The case with its polar read and prepared (the form a [`crate::Model`] keeps).
pub fn prepared_case(case: &Case) -> Result<Case> {
    let mut c = case.clone();
    load_polar(&mut c, None)?;
    let Some(pc) = c.aero.polar.as_mut() else {
        return Ok(c);
    };
    let Some(polar) = pc.data.clone() else {
        return Ok(c);
    };
    let view = polar.view(pc.reynolds_millions);
    let fit = fit_classic(&view);
    let mut p = case.aero.beddoes_leishman.clone();
    let alpha0 = match pc.parameters {
        ParameterSource::Case => pc.alpha0_deg.unwrap_or(0.0).to_radians(),
        ParameterSource::Polar => {
            let t = &polar.tables[0];
            let ua = &view.ua;
            p.cn_alpha = fit.cn_alpha_per_rad;
            p.alpha1_deg = fit.alpha1_deg;
            p.s1_deg = fit.s1_deg;
            p.s2_deg = fit.s2_deg;
            p.k0 = fit.k[0];
            p.k1 = fit.k[1];
            p.k2 = fit.k[2];
            p.m = 2.0;
            p.cm0 = fit.cm0;
            p.cn1 = if t.ua_included && !t.ua_defaulted.iter().any(|d| d == "Cn1") {
                ua.cn1
            } else {
                fit.cn1_estimate
            };
            p.tp = ua.t_p;
            p.tf0 = ua.t_f0;
            p.tv0 = ua.t_v0;
            p.tvl = ua.t_vl;
            p.a[0] = ua.a1;
            p.a[1] = ua.a2;
            p.b[0] = ua.b1;
            p.b[1] = ua.b2;
            fit.alpha0_deg.to_radians()
        }
    };
    p.validate("aero.polar (resolved beddoes_leishman parameters)")?;
    let table = match pc.separation {
        Separation::Table => Some(Arc::new(TableSeparation::new(
            view.clone(),
            p.cn_alpha,
            alpha0,
            p.alpha1_deg,
            p.cm0,
        ))),
        Separation::Fit => None,
    };
    pc.prepared = Some(Arc::new(PreparedAirfoil {
        view,
        fit,
        params: p,
        alpha0,
        table,
        use_cm: pc.use_cm,
    }));
    Ok(c)
}

/// The BL model on a polar: [`BeddoesLeishman`] run on `alpha - alpha0` (see the module
/// documentation), lift projected with the true angle.
#[derive(Debug, Clone)]
pub struct PolarBl {
    /// The model (with the table-driven separation if chosen).
    pub inner: BeddoesLeishman,
    /// Zero-lift angle (rad).
    pub alpha0: f64,
}

impl PolarBl {
    #[inline]
    fn shifted(&self, input: &AeroInput) -> AeroInput {
        AeroInput {
            alpha: input.alpha - self.alpha0,
            ..*input
        }
    }
}

impl AeroModel for PolarBl {
    type Mode = BlMode;

    fn n_states(&self) -> usize {
        self.inner.n_states()
    }

    fn speed(&self) -> f64 {
        self.inner.speed()
    }

    fn steady(&self, alpha: f64, x: &mut [f64]) -> BlMode {
        self.inner.steady(alpha - self.alpha0, x)
    }

    fn advance(&self, mode: &BlMode, elapsed: f64) -> BlMode {
        self.inner.advance(mode, elapsed)
    }

    fn advance_clock(&self, mode: &BlMode, elapsed: f64) -> BlMode {
        self.inner.advance_clock(mode, elapsed)
    }

    #[inline]
    fn loads(&self, x: &[f64], alpha: f64, q: f64, mode: &BlMode, branch: Branch) -> AeroLoads {
        let mut l = self.inner.loads(x, alpha - self.alpha0, q, mode, branch);
        if self.inner.n_states() == 8 {
            l.cl = l.cn;
            return l;
        }
        // Chord force of a cambered airfoil: eta Cn_alpha sqrt(f) (alpha_E - alpha0) tan(alpha_E)
        // to first order in alpha_E (the paper's eta Cn_alpha sqrt(f) alpha_E^2 for alpha0 = 0).
        let p = self.inner.params();
        let ae = self.inner.alpha_e(x);
        let fa = x[9].clamp(0.0, 1.0);
        l.ct = p.eta * p.cn_alpha * fa.sqrt() * ae * (ae + self.alpha0);
        let (sa, ca) = alpha.sin_cos();
        let sign = if self.inner.options().lift_ct_plus {
            1.0
        } else {
            -1.0
        };
        l.cl = l.cn * ca + sign * l.ct * sa;
        l
    }

    #[inline]
    fn derivatives(
        &self,
        x: &[f64],
        input: &AeroInput,
        mode: &BlMode,
        branch: Branch,
        dx: &mut [f64],
    ) {
        self.inner
            .derivatives(x, &self.shifted(input), mode, branch, dx)
    }

    fn stiff_diagonal(&self, mode: &BlMode, l: &mut [f64]) {
        self.inner.stiff_diagonal(mode, l)
    }

    fn update_mode(&self, x: &[f64], input: &AeroInput, mode: &mut BlMode, dt: f64) -> bool {
        self.inner.update_mode(x, &self.shifted(input), mode, dt)
    }

    fn guards(&self, x: &[f64], input: &AeroInput, mode: &BlMode, g: &mut [f64]) -> usize {
        self.inner.guards(x, &self.shifted(input), mode, g)
    }

    fn guard_uses_motion(&self, mode: &BlMode, i: usize) -> bool {
        self.inner.guard_uses_motion(mode, i)
    }

    fn slaved_states(&self, out: &mut [super::Slaved]) -> usize {
        // The inner model's inputs are alpha - alpha0: deviations from -alpha/a_i still remove
        // the stiff cancellation (the constant alpha0 enters as a smooth input).
        self.inner.slaved_states(out)
    }

    fn resolved_time_scale(&self) -> Option<f64> {
        self.inner.resolved_time_scale()
    }

    fn diagnostics(&self, x: &[f64], input: &AeroInput, mode: &BlMode) -> AeroDiagnostics {
        let mut d = self.inner.diagnostics(x, &self.shifted(input), mode);
        d.alpha_e += self.alpha0;
        d
    }

    fn nonsmooth_at(&self, x: &[f64], alpha: f64, mode: &BlMode) -> Vec<String> {
        let mut v = self.inner.nonsmooth_at(x, alpha - self.alpha0, mode);
        if self.inner.n_states() == 12 && self.inner_has_table() {
            v.retain(|s| !s.contains("Kirchhoff"));
        }
        v
    }

    fn state_scale(&self, i: usize) -> f64 {
        self.inner.state_scale(i)
    }

    fn input_point(&self) -> Option<f64> {
        self.inner.input_point()
    }
}

impl PolarBl {
    fn inner_has_table(&self) -> bool {
        self.inner.has_table()
    }
}

use super::openfast_ua::{UaVariant, UnsteadyAero, UnsteadyAeroModel};

impl crate::Model {
    /// The case's prepared polar, if it has one.
    pub fn prepared_airfoil(&self) -> Option<&Arc<PreparedAirfoil>> {
        self.case
            .aero
            .polar
            .as_ref()
            .and_then(|p| p.prepared.as_ref())
    }

    /// The BL model on the case's polar at airspeed `speed` (m/s), if the case has a polar.
    pub(crate) fn polar_bl_at(&self, speed: f64) -> Option<PolarBl> {
        let a = self.prepared_airfoil()?;
        let mut bl = BeddoesLeishman::new(
            &a.params,
            self.bl_options(),
            speed,
            self.case.flow.speed_of_sound_m_s,
            self.section.chord,
            self.section.x_ea,
        );
        if let Some(t) = &a.table {
            bl = bl.with_table(t.clone());
        }
        Some(PolarBl {
            inner: bl,
            alpha0: a.alpha0,
        })
    }

    fn ua_model(&self, v: UaVariant) -> Result<UnsteadyAero> {
        let a = self.prepared_airfoil().ok_or_else(|| {
            Error::invalid(
                "aero.polar",
                format!(
                    "`{}` needs a polar: add [aero.polar] file = \"...\" (an AirfoilInfo file with \
                     its UA coefficients, or a CSV polar) to the case",
                    self.kind.as_str()
                ),
            )
        })?;
        UnsteadyAero::new(
            a.view.clone(),
            v,
            self.section.chord,
            self.case.flow.speed_of_sound_m_s,
            a.use_cm,
        )
    }

    /// Check that the UnsteadyAero variant `v` can be built for this case.
    pub(crate) fn check_ua(&self, v: UaVariant) -> Result<()> {
        self.ua_model(v).map(|_| ())
    }

    /// The UnsteadyAero model at airspeed `speed` (m/s) as an aeroelastic model, its state
    /// initialised with the case's time step. Call [`crate::Model::check_ua`] first.
    pub(crate) fn ua_at(&self, v: UaVariant, speed: f64) -> Option<UnsteadyAeroModel> {
        let model = self.ua_model(v).ok()?;
        Some(UnsteadyAeroModel {
            model,
            speed,
            dt: self.case.simulation.dt_s,
            x_ea: self.section.x_ea,
        })
    }

    /// Eigenvalue analyses need a continuous-time model: refuse the discrete UnsteadyAero ones.
    pub(crate) fn require_continuous(&self, what: &str) -> Result<()> {
        if self.kind.is_discrete_time() {
            return Err(Error::invalid(
                "aero.model",
                format!(
                    "`{}` is a discrete-time model (OpenFAST UnsteadyAero): it has no continuous \
                     linearisation, so {what} is not available with it. Use `bl` with the same \
                     [aero.polar] (the 12-state model with table-driven separation) for {what}, \
                     or `sweep`/`simulate` with `{}` to find the flutter onset in the time domain",
                    self.kind.as_str(),
                    self.kind.as_str()
                ),
            ));
        }
        Ok(())
    }
}
