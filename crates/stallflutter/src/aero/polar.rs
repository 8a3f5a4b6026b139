//! Static airfoil polars: OpenFAST AirfoilInfo v1.01 files and plain CSV tables, their
//! interpolation (as OpenFAST's AirfoilInfo module does it), the unsteady-aerodynamics (UA)
//! coefficient block with its `Default` values, the separation point `f(alpha)` inverted from
//! the table, and a fit of the classic Beddoes–Leishman parameters.
//!
//! # Interpolation
//!
//! A table holds `Cl, Cd, Cm` against `alpha` from -180 to 180 deg. A coefficient at `alpha` is
//! read after wrapping `alpha` into `(-pi, pi]`, linearly (`InterpOrd = 1`, the default) or with
//! a natural cubic spline (`InterpOrd = 3`). A file with several tables is read at a Reynolds
//! number `Re` by linear interpolation in `ln(Re)` between the two bounding tables (clamped to
//! the first and last table outside their range), for the coefficients and for the UA block
//! alike (OpenFAST's `AFTabMod = 2`).
//!
//! # Separation point
//!
//! With the normal force `Cn = Cl cos(alpha) + (Cd - Cd0) sin(alpha)` of the table, Kirchhoff's
//! law `Cn = Cn_alpha (alpha - alpha0) ((1 + sqrt f)/2)^2` inverted gives
//! `f = (2 sqrt(Cn / (Cn_alpha (alpha - alpha0))) - 1)^2`, clipped to `[0, 1]` (a negative
//! ratio counts as 0). [`PolarView::f_static`] is this inversion; the UnsteadyAero Gonzalez
//! variant uses its own variant (`((3 sqrt r - 1)/2)^2`, in [`crate::aero::openfast_ua`]).

use crate::{Error, Result};
use serde::Serialize;
use std::f64::consts::PI;
use std::sync::Arc;

/// Interpolation order in `alpha`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum InterpOrder {
    /// Piecewise linear (`InterpOrd = 1`, OpenFAST's default).
    Linear,
    /// Natural cubic spline (`InterpOrd = 3`).
    Cubic,
}

/// The unsteady-aerodynamics coefficients of one table (OpenFAST's `UA_BL` block). Angles in
/// radians, time constants in semichords travelled.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct UaCoefficients {
    /// Zero-lift angle `alpha0` (rad).
    pub alpha0: f64,
    /// Angle of `f = 0.7` above `alpha0` (rad).
    pub alpha1: f64,
    /// Angle of `f = 0.7` below `alpha0` (rad).
    pub alpha2: f64,
    /// Chord-force recovery factor (set to 1 by UnsteadyAero when `FLookup` is true).
    pub eta_e: f64,
    /// Normal-force slope `C_nalpha` (1/rad).
    pub c_nalpha: f64,
    /// Separation-point time constant `T_f0`.
    pub t_f0: f64,
    /// Vortex-lift decay time constant `T_V0`.
    pub t_v0: f64,
    /// Leading-edge pressure time constant `T_p`.
    pub t_p: f64,
    /// Vortex travel time over the chord `T_VL`.
    pub t_vl: f64,
    /// Wagner constant `b1`.
    pub b1: f64,
    /// Wagner constant `b2`.
    pub b2: f64,
    /// Pitch-rate moment constant `b5`.
    pub b5: f64,
    /// Wagner constant `A1`.
    pub a1: f64,
    /// Wagner constant `A2`.
    pub a2: f64,
    /// Pitch-rate moment constant `A5`.
    pub a5: f64,
    /// Exponential-fit constants `S1..S4` (rad), used only without `FLookup`.
    pub s: [f64; 4],
    /// Critical normal force for leading-edge separation, positive incidence.
    pub cn1: f64,
    /// Critical normal force for leading-edge separation, negative incidence.
    pub cn2: f64,
    /// Strouhal number of vortex shedding `St_sh`.
    pub st_sh: f64,
    /// Drag at zero lift `Cd0`.
    pub cd0: f64,
    /// Moment about the quarter chord at zero lift `Cm0`.
    pub cm0: f64,
    /// Centre-of-pressure constants `k0..k3` (UAMod 1 only).
    pub k: [f64; 4],
    /// Vortex chord-force constant `k1_hat` (UAMod 1 only).
    pub k1_hat: f64,
    /// Vortex centre-of-pressure constant `x_cp_bar`.
    pub x_cp_bar: f64,
    /// Incidence above which UA is blended out (rad).
    pub ua_cutout: f64,
    /// Width of the blend below the cut-out (rad).
    pub ua_cutout_delta: f64,
    /// Reduced-frequency cut-off of the input filter.
    pub filt_cutoff: f64,
}

impl UaCoefficients {
    /// Where the blend to steady coefficients starts, `|UACutout| - |UACutout_delta|` (rad).
    pub fn ua_cutout_blend(&self) -> f64 {
        (self.ua_cutout.abs() - self.ua_cutout_delta.abs()).max(0.0)
    }

    fn lerp(a: &Self, b: &Self, w: f64) -> Self {
        let l = |x: f64, y: f64| x + w * (y - x);
        Self {
            alpha0: l(a.alpha0, b.alpha0),
            alpha1: l(a.alpha1, b.alpha1),
            alpha2: l(a.alpha2, b.alpha2),
            eta_e: l(a.eta_e, b.eta_e),
            c_nalpha: l(a.c_nalpha, b.c_nalpha),
            t_f0: l(a.t_f0, b.t_f0),
            t_v0: l(a.t_v0, b.t_v0),
            t_p: l(a.t_p, b.t_p),
            t_vl: l(a.t_vl, b.t_vl),
            b1: l(a.b1, b.b1),
            b2: l(a.b2, b.b2),
            b5: l(a.b5, b.b5),
            a1: l(a.a1, b.a1),
            a2: l(a.a2, b.a2),
            a5: l(a.a5, b.a5),
            s: [0, 1, 2, 3].map(|i| l(a.s[i], b.s[i])),
            cn1: l(a.cn1, b.cn1),
            cn2: l(a.cn2, b.cn2),
            st_sh: l(a.st_sh, b.st_sh),
            cd0: l(a.cd0, b.cd0),
            cm0: l(a.cm0, b.cm0),
            k: [0, 1, 2, 3].map(|i| l(a.k[i], b.k[i])),
            k1_hat: l(a.k1_hat, b.k1_hat),
            x_cp_bar: l(a.x_cp_bar, b.x_cp_bar),
            ua_cutout: l(a.ua_cutout, b.ua_cutout),
            ua_cutout_delta: l(a.ua_cutout_delta, b.ua_cutout_delta),
            filt_cutoff: l(a.filt_cutoff, b.filt_cutoff),
        }
    }
}

/// One table of a polar.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PolarTable {
    /// Reynolds number (millions).
    pub re_millions: f64,
    /// User property (control setting).
    pub user_prop: f64,
    /// Whether the file gave the UA block (`InclUAdata`); otherwise every UA value is a default.
    pub ua_included: bool,
    /// The UA coefficients: the file's values, and computed defaults where the file says
    /// `Default` or omits the line.
    pub ua: UaCoefficients,
    /// Names of the UA coefficients that were computed or defaulted.
    pub ua_defaulted: Vec<String>,
    /// Angles of attack (rad), strictly increasing from -pi to pi.
    pub alpha: Vec<f64>,
    /// Lift coefficients.
    pub cl: Vec<f64>,
    /// Drag coefficients.
    pub cd: Vec<f64>,
    /// Moment coefficients about the quarter chord (zeros if the file has no Cm column).
    pub cm: Vec<f64>,
    /// Second derivatives of the natural cubic splines of `[cl, cd, cm]` (empty for linear).
    #[serde(skip)]
    spline: Vec<[f64; 3]>,
}

/// A static polar: one or more tables.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Polar {
    /// Where it was read from (file name), for messages.
    pub source: String,
    /// Interpolation order in alpha.
    pub interp: InterpOrder,
    /// Whether the tables have a Cm column.
    pub has_cm: bool,
    /// The tables, in file order (Reynolds numbers increasing if more than one).
    pub tables: Vec<PolarTable>,
    /// Non-fatal findings (e.g. end values at -180 and 180 deg that differ).
    pub warnings: Vec<String>,
}

/// Static coefficients at one angle of attack.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Coefs {
    /// Lift.
    pub cl: f64,
    /// Drag.
    pub cd: f64,
    /// Moment about the quarter chord.
    pub cm: f64,
}

/// Wrap an angle (rad) into `(-pi, pi]` (NWTC `MPi2Pi`).
pub fn wrap_pi(a: f64) -> f64 {
    let two_pi = 2.0 * PI;
    let mut x = a.rem_euclid(two_pi);
    if x > PI {
        x -= two_pi;
    }
    x
}

/// Shift `new` by multiples of `2 pi` to within `pi` of `old` (NWTC `AddOrSub2Pi`).
pub fn add_or_sub_2pi(old: f64, new: f64) -> f64 {
    let mut n = new;
    let mut d = old - n;
    let mut guard = 0;
    while d.abs() > PI && guard < 1000 {
        n += (2.0 * PI).copysign(d);
        d = old - n;
        guard += 1;
    }
    n
}

/// Linear interpolation of `y(x)` at `xv` with `x` increasing, clamped at the ends (NWTC
/// `InterpStp`).
pub fn interp_clamped(xv: f64, x: &[f64], y: &[f64]) -> f64 {
    let n = x.len();
    if n == 0 {
        return f64::NAN;
    }
    if xv <= x[0] {
        return y[0];
    }
    if xv >= x[n - 1] {
        return y[n - 1];
    }
    let j = x.partition_point(|&v| v <= xv).clamp(1, n - 1);
    let (x0, x1) = (x[j - 1], x[j]);
    y[j - 1] + (y[j] - y[j - 1]) * (xv - x0) / (x1 - x0)
}

/// Natural cubic spline second derivatives of `y(x)`.
fn natural_spline(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    let mut m = vec![0.0; n];
    if n < 3 {
        return m;
    }
    // Tridiagonal system for interior second derivatives (Thomas algorithm).
    let mut c = vec![0.0; n];
    let mut d = vec![0.0; n];
    for i in 1..n - 1 {
        let h0 = x[i] - x[i - 1];
        let h1 = x[i + 1] - x[i];
        let a = h0 / 6.0;
        let b = (h0 + h1) / 3.0;
        let cc = h1 / 6.0;
        let r = (y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0;
        let denom = b - a * c[i - 1];
        c[i] = cc / denom;
        d[i] = (r - a * d[i - 1]) / denom;
    }
    for i in (1..n - 1).rev() {
        m[i] = d[i] - c[i] * m[i + 1];
    }
    m
}

impl PolarTable {
    fn new_raw(
        re_millions: f64,
        user_prop: f64,
        alpha: Vec<f64>,
        cl: Vec<f64>,
        cd: Vec<f64>,
        cm: Vec<f64>,
    ) -> Self {
        Self {
            re_millions,
            user_prop,
            ua_included: false,
            ua: UaCoefficients::numeric_defaults(),
            ua_defaulted: Vec::new(),
            alpha,
            cl,
            cd,
            cm,
            spline: Vec::new(),
        }
    }

    fn prepare(&mut self, interp: InterpOrder) {
        self.spline = match interp {
            InterpOrder::Linear => Vec::new(),
            InterpOrder::Cubic => {
                let a = natural_spline(&self.alpha, &self.cl);
                let b = natural_spline(&self.alpha, &self.cd);
                let c = natural_spline(&self.alpha, &self.cm);
                (0..self.alpha.len()).map(|i| [a[i], b[i], c[i]]).collect()
            }
        };
    }

    /// Static coefficients at `alpha` (rad), wrapped into `(-pi, pi]`.
    pub fn coefs(&self, alpha: f64) -> Coefs {
        let x = &self.alpha;
        let n = x.len();
        let a = wrap_pi(alpha);
        if a <= x[0] {
            return Coefs {
                cl: self.cl[0],
                cd: self.cd[0],
                cm: self.cm[0],
            };
        }
        if a >= x[n - 1] {
            return Coefs {
                cl: self.cl[n - 1],
                cd: self.cd[n - 1],
                cm: self.cm[n - 1],
            };
        }
        let j = x.partition_point(|&v| v <= a).clamp(1, n - 1);
        let (x0, x1) = (x[j - 1], x[j]);
        let h = x1 - x0;
        let t = (a - x0) / h;
        let ys = [(&self.cl, 0usize), (&self.cd, 1), (&self.cm, 2)];
        let mut out = [0.0; 3];
        for (y, k) in ys {
            let lin = y[j - 1] + t * (y[j] - y[j - 1]);
            out[k] = if self.spline.is_empty() {
                lin
            } else {
                let (m0, m1) = (self.spline[j - 1][k], self.spline[j][k]);
                let (aa, bb) = (1.0 - t, t);
                lin + ((aa * aa * aa - aa) * m0 + (bb * bb * bb - bb) * m1) * h * h / 6.0
            };
        }
        Coefs {
            cl: out[0],
            cd: out[1],
            cm: out[2],
        }
    }
}

impl UaCoefficients {
    /// The numeric defaults of AirfoilInfo (values that are not computed from the table).
    fn numeric_defaults() -> Self {
        Self {
            alpha0: 0.0,
            alpha1: 0.0,
            alpha2: 0.0,
            eta_e: 1.0,
            c_nalpha: 2.0 * PI,
            t_f0: 3.0,
            t_v0: 6.0,
            t_p: 1.7,
            t_vl: 11.0,
            b1: 0.14,
            b2: 0.53,
            b5: 5.0,
            a1: 0.3,
            a2: 0.7,
            a5: 1.0,
            s: [0.0; 4],
            cn1: 0.0,
            cn2: 0.0,
            st_sh: 0.19,
            cd0: 0.0,
            cm0: 0.0,
            k: [0.0; 4],
            k1_hat: 0.0,
            x_cp_bar: 0.2,
            ua_cutout: 45f64.to_radians(),
            ua_cutout_delta: 5f64.to_radians(),
            filt_cutoff: 0.5,
        }
    }
}

/// Which UA values the file left to be computed from the table.
#[derive(Debug, Clone, Copy, Default)]
struct Computed {
    alpha0: bool,
    alpha1: bool,
    alpha2: bool,
    c_nalpha: bool,
    cn1: bool,
    cn2: bool,
    cd0: bool,
    cm0: bool,
}

impl Computed {
    fn all() -> Self {
        Self {
            alpha0: true,
            alpha1: true,
            alpha2: true,
            c_nalpha: true,
            cn1: true,
            cn2: true,
            cd0: true,
            cm0: true,
        }
    }
}

/// Triweight kernel smoothing of `f(x)` (`x` increasing) with radius `r` (NWTC
/// `kernelSmoothing`; points farther than `r` have zero weight, so only the window is summed).
fn kernel_smooth(x: &[f64], f: &[f64], r: f64) -> Vec<f64> {
    let r = r.abs().max(f64::EPSILON);
    let w = 35.0 / 32.0;
    let mut lo = 0;
    x.iter()
        .map(|&xj| {
            while lo < x.len() && x[lo] < xj - r {
                lo += 1;
            }
            let mut ks = 0.0;
            let mut s = 0.0;
            for i in lo..x.len() {
                if x[i] > xj + r {
                    break;
                }
                let u = ((x[i] - xj) / r).clamp(-1.0, 1.0);
                let k = w * (1.0 - u * u).powi(3);
                ks += k;
                s += k * f[i];
            }
            if ks > 0.0 {
                s / ks
            } else {
                0.0
            }
        })
        .collect()
}

/// Compute the UA values that the file did not give, from the table (OpenFAST AirfoilInfo's
/// `CalculateUACoeffs` for the Cn-based separation function of the BL models).
fn compute_ua_defaults(t: &mut PolarTable, c: Computed, has_cm: bool) {
    let n = t.alpha.len();
    let a = &t.alpha;
    let lim = 20f64.to_radians();
    // Index (1-based like the reference) of the minimum Cd within |alpha| <= 20 deg.
    let mut i_cd_min = 1usize;
    let mut best = f64::INFINITY;
    for r in 0..n {
        if a[r].abs() <= lim && t.cd[r] < best {
            best = t.cd[r];
            i_cd_min = r + 1;
        }
    }
    if c.cd0 {
        t.ua.cd0 = t.cd[i_cd_min - 1];
    }
    let alpha_at_cd_min = a[i_cd_min - 1];
    let cn: Vec<f64> = (0..n)
        .map(|r| t.cl[r] * a[r].cos() + (t.cd[r] - t.ua.cd0) * a[r].sin())
        .collect();
    let m = n - 1;
    let mut cn_raw = vec![0.0; m];
    let mut cl_slope = vec![0.0; m];
    let mut amid = vec![0.0; m];
    for r in 0..m {
        let h = a[r + 1] - a[r];
        cn_raw[r] = (cn[r + 1] - cn[r]) / h;
        cl_slope[r] = (t.cl[r + 1] - t.cl[r]) / h;
        amid[r] = 0.5 * (a[r + 1] + a[r]);
    }
    let cn_slope = kernel_smooth(&amid, &cn_raw, 2f64.to_radians());
    let slope_at_cd_min = interp_clamped(alpha_at_cd_min, &amid, &cn_slope);
    let s = |i: usize| cn_slope[i.clamp(1, m) - 1];
    // alphaUpper.
    let mut i_high = amid
        .iter()
        .position(|&v| v >= lim)
        .map(|i| i + 1)
        .unwrap_or(0);
    if i_high < i_cd_min {
        i_high = m;
    }
    let mut maxs = slope_at_cd_min;
    let mut i_high2 = i_cd_min;
    for row in i_cd_min..=i_high.min(m) {
        i_high2 = row;
        if s(row) > maxs {
            maxs = s(row);
        }
        if s(row) < 0.9 * maxs {
            break;
        }
    }
    let alpha_upper = if i_high2 == i_cd_min {
        alpha_at_cd_min
    } else {
        let i = (i_high2.max(2) - 1).min(m);
        amid[i - 1]
    };
    // alphaLower.
    let mut i_low = amid
        .iter()
        .rposition(|&v| v <= -lim)
        .map(|i| i + 1)
        .unwrap_or(0);
    if i_low > i_cd_min {
        i_low = 1;
    }
    let i_low_lim = i_low.max(1);
    let mut maxs = slope_at_cd_min;
    let start = (i_high2 as i64 - 1)
        .min(i_cd_min as i64 - 1)
        .min(m as i64)
        .max(1) as usize;
    let mut i_low2 = start;
    let mut row = start;
    while row >= i_low_lim {
        i_low2 = row;
        if s(row) > maxs {
            maxs = s(row);
        }
        if s(row) < 0.9 * maxs {
            break;
        }
        if row == 1 {
            break;
        }
        row -= 1;
    }
    let alpha_lower = if i_low2 == i_cd_min {
        alpha_at_cd_min
    } else {
        let i = (i_low2 + 1).clamp(1, m);
        amid[i - 1]
    };
    let (lo, hi) = (i_low_lim.min(m), i_high.clamp(1, m));
    let (lo, hi) = (lo.min(hi), lo.max(hi));
    if c.c_nalpha {
        t.ua.c_nalpha = cn_slope[lo - 1..hi]
            .iter()
            .cloned()
            .fold(f64::NEG_INFINITY, f64::max);
    }
    let c_lalpha = cl_slope[lo - 1..hi]
        .iter()
        .cloned()
        .fold(f64::NEG_INFINITY, f64::max);
    if c.alpha0 {
        t.ua.alpha0 = if c_lalpha == 0.0 {
            0.0
        } else {
            let at = 0.5 * (alpha_lower + alpha_upper);
            at - interp_clamped(at, a, &t.cl) / c_lalpha
        };
    }
    if c.cm0 {
        t.ua.cm0 = if has_cm {
            interp_clamped(t.ua.alpha0, a, &t.cm)
        } else {
            0.0
        };
    }
    // Separation function on the table (Cn based) for alpha1, alpha2, Cn1, Cn2.
    let (al, au) = if alpha_lower > alpha_upper {
        (alpha_upper, alpha_lower)
    } else {
        (alpha_lower, alpha_upper)
    };
    let f_st = separation_column(a, &cn, al, au);
    let mut i_lo = 1usize;
    let mut f_lo = f64::MAX;
    let mut i_hi = n;
    let mut f_hi = f64::MAX;
    for r in 0..n {
        let d = (f_st[r] - 0.7).abs();
        if a[r] < al {
            if d < f_lo {
                i_lo = r + 1;
                f_lo = d;
            }
        } else if a[r] > au && d < f_hi {
            i_hi = r + 1;
            f_hi = d;
        }
    }
    let fs = |i: usize| f_st[i - 1];
    let al_ = |i: usize| a[i - 1];
    if c.alpha2 {
        let i2 = if (fs(i_lo) < 0.7 && i_lo < n) || i_lo == 1 {
            i_lo + 1
        } else {
            i_lo - 1
        };
        let slope = (fs(i_lo) - fs(i2)) / (al_(i_lo) - al_(i2));
        t.ua.alpha2 = if slope == 0.0 {
            al_(i_lo)
        } else {
            (0.7 - fs(i_lo)) / slope + al_(i_lo)
        };
    }
    if c.alpha1 {
        let i2 = if (fs(i_hi) < 0.7 && i_hi > 1) || i_hi == n {
            i_hi - 1
        } else {
            i_hi + 1
        };
        let slope = (fs(i_hi) - fs(i2)) / (al_(i_hi) - al_(i2));
        t.ua.alpha1 = if slope == 0.0 {
            al_(i_hi)
        } else {
            (0.7 - fs(i_hi)) / slope + al_(i_hi)
        };
    }
    if c.cn1 {
        t.ua.cn1 = interp_clamped(t.ua.alpha1, a, &cn);
    }
    if c.cn2 {
        t.ua.cn2 = interp_clamped(t.ua.alpha2, a, &cn);
    }
}

/// The tabulated separation function of AirfoilInfo (`ComputeUASeparationFunction` and
/// `..._zero` for a Cn-based function): only its values are needed here.
fn separation_column(a: &[f64], cn: &[f64], al: f64, au: f64) -> Vec<f64> {
    let n = a.len();
    // Index (1-based) of the table angle closest to alphaLower, then alphaUpper.
    let locate = |x: f64| -> usize { a.partition_point(|&v| v <= x) }; // a[i-1] <= x < a[i]
    let mut i_low = locate(al).max(1);
    if i_low < n {
        if a[i_low] - al < al - a[i_low - 1] && au > a[i_low] {
            i_low += 1;
        }
    } else {
        i_low = n - 1;
    }
    let c_lower = interp_clamped(al, a, cn);
    let mut i_high = locate(au).max(1);
    if i_high < n {
        if i_high >= i_low {
            if a[i_high] - au < au - a[i_high - 1] {
                i_high += 1;
            }
        } else {
            i_high = i_low + 1;
        }
    }
    let c_upper = interp_clamped(au, a, cn);
    let rate = |i1: usize, i2: usize| -> f64 {
        let r = (cn[i1 - 1] - cn[i2 - 1]) / (a[i1 - 1] - a[i2 - 1]);
        r.max(f64::EPSILON.sqrt())
    };
    let rate_lower = rate(i_low, (i_low + 1).min(n));
    let rate_upper = rate(i_high, i_high.max(2) - 1);
    let mut fa = vec![0.0; n];
    for r in 1..=n {
        fa[r - 1] = if r < i_low {
            (a[r - 1] - al) * rate_lower + c_lower
        } else if r <= i_high {
            cn[r - 1]
        } else {
            (a[r - 1] - au) * rate_upper + c_upper
        };
    }
    let off = 0.5 * (c_lower + c_upper);
    let mut f = vec![0.0; n];
    for r in 0..n {
        let den = fa[r] - off;
        let v = if den.abs() < 1e-12 {
            1.0
        } else {
            let ratio = ((cn[r] - off) / den).max(0.25);
            (2.0 * ratio.sqrt() - 1.0).powi(2)
        };
        f[r] = v.clamp(0.0, 1.0);
    }
    // Zero outside the minima of f below alphaLower and above alphaUpper.
    let mut i_lo = 1usize;
    let mut f_lo = f64::MAX;
    let mut i_hi = n;
    let mut f_hi = f64::MAX;
    for r in 0..n {
        if a[r] < al {
            if f[r] <= f_lo {
                f_lo = f[r];
                i_lo = r + 1;
            }
        } else if a[r] > au && f[r] < f_hi {
            f_hi = f[r];
            i_hi = r + 1;
        }
    }
    for v in f.iter_mut().take(i_lo) {
        *v = 0.0;
    }
    for v in f.iter_mut().skip(i_hi - 1) {
        *v = 0.0;
    }
    f
}

fn bad(source: &str, line: usize, msg: impl std::fmt::Display) -> Error {
    Error::invalid("polar", format!("{source}, line {line}: {msg}"))
}

/// One meaningful line of an AirfoilInfo file: its tokens and its line number (1-based).
struct Line<'a> {
    no: usize,
    text: &'a str,
    toks: Vec<&'a str>,
}

/// Split a line into tokens, keeping a quoted string as one token (without the quotes).
fn tokens(s: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let b = s.as_bytes();
    let mut i = 0;
    while i < b.len() {
        let ch = b[i];
        if ch == b' ' || ch == b'\t' || ch == b',' {
            i += 1;
            continue;
        }
        if ch == b'"' || ch == b'\'' {
            let start = i + 1;
            let mut j = start;
            while j < b.len() && b[j] != ch {
                j += 1;
            }
            out.push(&s[start..j]);
            i = j + 1;
            continue;
        }
        let start = i;
        while i < b.len() && !matches!(b[i], b' ' | b'\t' | b',') {
            i += 1;
        }
        out.push(&s[start..i]);
    }
    out
}

struct Cursor<'a> {
    lines: Vec<Line<'a>>,
    pos: usize,
    source: String,
    last_line: usize,
}

impl<'a> Cursor<'a> {
    fn new(text: &'a str, source: &str) -> Self {
        let mut lines = Vec::new();
        let mut last = 0;
        for (i, raw) in text.lines().enumerate() {
            last = i + 1;
            let t = raw.trim();
            if t.is_empty() || t.starts_with('!') || t.starts_with('#') {
                continue;
            }
            lines.push(Line {
                no: i + 1,
                text: t,
                toks: tokens(t),
            });
        }
        Self {
            lines,
            pos: 0,
            source: source.to_string(),
            last_line: last,
        }
    }

    fn peek(&self) -> Option<&Line<'a>> {
        self.lines.get(self.pos)
    }

    fn here(&self) -> usize {
        self.peek().map(|l| l.no).unwrap_or(self.last_line + 1)
    }

    /// The value token of the line `VALUE NAME ...` if NAME matches (case-insensitive);
    /// `None` (nothing consumed) otherwise.
    fn optional(&mut self, name: &str) -> Option<(&'a str, usize)> {
        let l = self.peek()?;
        if l.toks.len() >= 2 && l.toks[1].eq_ignore_ascii_case(name) {
            let v = (l.toks[0], l.no);
            self.pos += 1;
            Some(v)
        } else {
            None
        }
    }

    fn required(&mut self, name: &str) -> Result<(&'a str, usize)> {
        match self.optional(name) {
            Some(v) => Ok(v),
            None => Err(match self.peek() {
                Some(l) => bad(
                    &self.source,
                    l.no,
                    format!("expected the value of `{name}`, found `{}`", l.text),
                ),
                None => bad(
                    &self.source,
                    self.here(),
                    format!("unexpected end of file: expected `{name}`"),
                ),
            }),
        }
    }

    fn number(&self, v: &str, line: usize, name: &str) -> Result<f64> {
        match v.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            Ok(_) => Err(bad(
                &self.source,
                line,
                format!("`{name}` is not finite (`{v}`)"),
            )),
            Err(_) => Err(bad(
                &self.source,
                line,
                format!("`{name}` = `{v}` is not a number"),
            )),
        }
    }

    /// A number, or `None` for `Default`/missing line.
    fn number_or_default(&mut self, name: &str) -> Result<Option<f64>> {
        match self.optional(name) {
            None => Ok(None),
            Some((v, no)) => {
                if v.eq_ignore_ascii_case("default") {
                    Ok(None)
                } else {
                    self.number(v, no, name).map(Some)
                }
            }
        }
    }
}

fn check_table(
    source: &str,
    alpha_deg: &[(f64, usize)],
    warnings: &mut Vec<String>,
    t: &PolarTable,
    table_line: usize,
) -> Result<()> {
    if alpha_deg.len() < 3 {
        return Err(bad(
            source,
            table_line,
            format!("a table needs at least 3 rows, got {}", alpha_deg.len()),
        ));
    }
    for w in alpha_deg.windows(2) {
        if w[1].0 <= w[0].0 {
            return Err(bad(
                source,
                w[1].1,
                format!(
                    "alpha must increase strictly: {} deg follows {} deg",
                    w[1].0, w[0].0
                ),
            ));
        }
    }
    let (first, last) = (alpha_deg[0], alpha_deg[alpha_deg.len() - 1]);
    if (first.0 + 180.0).abs() > 1e-3 {
        return Err(bad(
            source,
            first.1,
            format!(
                "the table must start at alpha = -180 deg, starts at {} deg",
                first.0
            ),
        ));
    }
    if (last.0 - 180.0).abs() > 1e-3 {
        return Err(bad(
            source,
            last.1,
            format!(
                "the table must end at alpha = 180 deg, ends at {} deg",
                last.0
            ),
        ));
    }
    let n = t.cl.len();
    if (t.cl[0] - t.cl[n - 1]).abs() > 1e-6
        || (t.cd[0] - t.cd[n - 1]).abs() > 1e-6
        || (t.cm[0] - t.cm[n - 1]).abs() > 1e-6
    {
        warnings.push(format!(
            "{source}: table at Re = {} M: the coefficients at -180 and 180 deg differ",
            t.re_millions
        ));
    }
    Ok(())
}

impl Polar {
    /// Read a polar file: AirfoilInfo (`.dat` or anything not ending in `.csv`) or CSV.
    pub fn from_file(path: &std::path::Path) -> Result<Self> {
        let text = crate::input::read_text(path)?;
        let name = path.display().to_string();
        if path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("csv"))
        {
            Self::from_csv_str(&text, &name)
        } else {
            Self::from_airfoilinfo_str(&text, &name)
        }
    }

    /// Parse an OpenFAST AirfoilInfo v1.01 file (`source` names it in messages). Lines
    /// starting with `!` or `#` are comments; every other line is `VALUE NAME ...`, matched by
    /// NAME; the UA block lines may be missing or say `Default`. Table columns: alpha (deg),
    /// Cl, Cd and, if present in every row, Cm.
    pub fn from_airfoilinfo_str(text: &str, source: &str) -> Result<Self> {
        let text = crate::input::strip_bom(text);
        let mut c = Cursor::new(text, source);
        let mut warnings = Vec::new();
        let interp = match c.optional("InterpOrd") {
            None => InterpOrder::Linear,
            Some((v, no)) => {
                if v.eq_ignore_ascii_case("default") {
                    InterpOrder::Linear
                } else {
                    match c.number(v, no, "InterpOrd")? as i64 {
                        1 => InterpOrder::Linear,
                        3 => InterpOrder::Cubic,
                        o => {
                            return Err(bad(
                                source,
                                no,
                                format!("InterpOrd must be 1 or 3, got {o}"),
                            ))
                        }
                    }
                }
            }
        };
        let _ = c.optional("RelThickness");
        let (v, no) = c.required("NonDimArea")?;
        c.number(v, no, "NonDimArea")?;
        let (v, no) = c.required("NumCoords")?;
        let ncoord = c.number(v, no, "NumCoords")?;
        if ncoord < 0.0 || ncoord.fract() != 0.0 || ncoord > 1e6 {
            return Err(bad(source, no, "NumCoords must be a non-negative integer"));
        }
        for _ in 0..ncoord as usize {
            match c.peek() {
                Some(l) if l.toks.len() >= 2 => {
                    let no = l.no;
                    let (x, y) = (l.toks[0], l.toks[1]);
                    c.number(x, no, "X_Coord")?;
                    c.number(y, no, "Y_Coord")?;
                    c.pos += 1;
                }
                _ => {
                    return Err(bad(
                        source,
                        c.here(),
                        "missing airfoil coordinates (NumCoords)",
                    ))
                }
            }
        }
        let _ = c.optional("BL_file");
        let (v, no) = c.required("NumTabs")?;
        let ntab = c.number(v, no, "NumTabs")?;
        if ntab < 1.0 || ntab.fract() != 0.0 || ntab > 1000.0 {
            return Err(bad(
                source,
                no,
                format!("NumTabs must be an integer >= 1, got {v}"),
            ));
        }
        let mut tables = Vec::new();
        let mut has_cm: Option<bool> = None;
        for _ in 0..ntab as usize {
            let (v, re_line) = c.required("Re")?;
            let re = c.number(v, re_line, "Re")?;
            if re <= 0.0 {
                return Err(bad(source, re_line, "Re must be > 0"));
            }
            let user_prop = match c.optional("UserProp").or_else(|| c.optional("Ctrl")) {
                Some((v, no)) => c.number(v, no, "UserProp")?,
                None => return Err(bad(source, c.here(), "expected the value of `UserProp`")),
            };
            let incl = match c.optional("InclUAdata") {
                None => false,
                Some((v, no)) => parse_bool(v).ok_or_else(|| {
                    bad(
                        source,
                        no,
                        format!("InclUAdata must be True or False, got `{v}`"),
                    )
                })?,
            };
            let mut ua = UaCoefficients::numeric_defaults();
            let mut comp = Computed::all();
            let mut defaulted: Vec<String> = Vec::new();
            if incl {
                let mut read = |c: &mut Cursor,
                                name: &str,
                                deg: bool,
                                slot: &mut f64,
                                computed: Option<&mut bool>|
                 -> Result<()> {
                    match c.number_or_default(name)? {
                        Some(v) => {
                            *slot = if deg { v.to_radians() } else { v };
                            if let Some(f) = computed {
                                *f = false;
                            }
                        }
                        None => defaulted.push(name.to_string()),
                    }
                    Ok(())
                };
                read(
                    &mut c,
                    "alpha0",
                    true,
                    &mut ua.alpha0,
                    Some(&mut comp.alpha0),
                )?;
                read(
                    &mut c,
                    "alpha1",
                    true,
                    &mut ua.alpha1,
                    Some(&mut comp.alpha1),
                )?;
                read(
                    &mut c,
                    "alpha2",
                    true,
                    &mut ua.alpha2,
                    Some(&mut comp.alpha2),
                )?;
                let mut unused = 0.0;
                read(&mut c, "alphaUpper", true, &mut unused, None)?;
                read(&mut c, "alphaLower", true, &mut unused, None)?;
                read(&mut c, "eta_e", false, &mut ua.eta_e, None)?;
                read(
                    &mut c,
                    "C_nalpha",
                    false,
                    &mut ua.c_nalpha,
                    Some(&mut comp.c_nalpha),
                )?;
                read(&mut c, "C_lalpha", false, &mut unused, None)?;
                read(&mut c, "T_f0", false, &mut ua.t_f0, None)?;
                read(&mut c, "T_V0", false, &mut ua.t_v0, None)?;
                read(&mut c, "T_p", false, &mut ua.t_p, None)?;
                read(&mut c, "T_VL", false, &mut ua.t_vl, None)?;
                read(&mut c, "b1", false, &mut ua.b1, None)?;
                read(&mut c, "b2", false, &mut ua.b2, None)?;
                read(&mut c, "b5", false, &mut ua.b5, None)?;
                read(&mut c, "A1", false, &mut ua.a1, None)?;
                read(&mut c, "A2", false, &mut ua.a2, None)?;
                read(&mut c, "A5", false, &mut ua.a5, None)?;
                for (i, nm) in ["S1", "S2", "S3", "S4"].iter().enumerate() {
                    read(&mut c, nm, false, &mut ua.s[i], None)?;
                }
                read(&mut c, "Cn1", false, &mut ua.cn1, Some(&mut comp.cn1))?;
                read(&mut c, "Cn2", false, &mut ua.cn2, Some(&mut comp.cn2))?;
                read(&mut c, "St_sh", false, &mut ua.st_sh, None)?;
                read(&mut c, "Cd0", false, &mut ua.cd0, Some(&mut comp.cd0))?;
                read(&mut c, "Cm0", false, &mut ua.cm0, Some(&mut comp.cm0))?;
                for (i, nm) in ["k0", "k1", "k2", "k3"].iter().enumerate() {
                    read(&mut c, nm, false, &mut ua.k[i], None)?;
                }
                read(&mut c, "k1_hat", false, &mut ua.k1_hat, None)?;
                read(&mut c, "x_cp_bar", false, &mut ua.x_cp_bar, None)?;
                read(&mut c, "UACutout", true, &mut ua.ua_cutout, None)?;
                read(
                    &mut c,
                    "UACutout_delta",
                    true,
                    &mut ua.ua_cutout_delta,
                    None,
                )?;
                read(&mut c, "filtCutOff", false, &mut ua.filt_cutoff, None)?;
                defaulted
                    .retain(|d| !matches!(d.as_str(), "alphaUpper" | "alphaLower" | "C_lalpha"));
            } else {
                defaulted.push("all (InclUAdata = False)".to_string());
            }
            let (v, nalf_line) = c.required("NumAlf")?;
            let nalf = c.number(v, nalf_line, "NumAlf")?;
            if nalf < 1.0 || nalf.fract() != 0.0 || nalf > 1e7 {
                return Err(bad(
                    source,
                    nalf_line,
                    format!("NumAlf must be a positive integer, got {v}"),
                ));
            }
            let nalf = nalf as usize;
            let mut alpha_deg = Vec::with_capacity(nalf);
            let (mut cl, mut cd, mut cm) = (Vec::new(), Vec::new(), Vec::new());
            let mut cm_here = true;
            for r in 0..nalf {
                let l = match c.peek() {
                    Some(l) => l,
                    None => {
                        return Err(bad(
                            source,
                            c.here(),
                            format!("the table announced {nalf} rows (line {nalf_line}) but the file ends after {r}"),
                        ))
                    }
                };
                let no = l.no;
                let vals: Vec<&str> = l.toks.clone();
                if vals.len() < 3 {
                    return Err(bad(
                        source,
                        no,
                        format!(
                            "table row {} needs alpha, Cl, Cd (and Cm): `{}`",
                            r + 1,
                            l.text
                        ),
                    ));
                }
                let mut nums = [0.0; 4];
                let k = vals.len().min(4);
                for (j, s) in vals.iter().take(k).enumerate() {
                    nums[j] = match s.parse::<f64>() {
                        Ok(x) if x.is_finite() => x,
                        _ => {
                            return Err(bad(
                                source,
                                no,
                                format!("table row {}: `{s}` is not a finite number", r + 1),
                            ))
                        }
                    };
                }
                if k < 4 {
                    cm_here = false;
                }
                alpha_deg.push((nums[0], no));
                cl.push(nums[1]);
                cd.push(nums[2]);
                cm.push(if k >= 4 { nums[3] } else { 0.0 });
                c.pos += 1;
            }
            match has_cm {
                None => has_cm = Some(cm_here),
                Some(h) if h != cm_here => {
                    return Err(bad(
                        source,
                        nalf_line,
                        "all tables must have the same columns (Cm in all or none)",
                    ))
                }
                _ => {}
            }
            if !cm_here {
                cm.iter_mut().for_each(|v| *v = 0.0);
            }
            let alpha: Vec<f64> = alpha_deg.iter().map(|a| a.0.to_radians()).collect();
            let mut t = PolarTable::new_raw(re, user_prop, alpha, cl, cd, cm);
            check_table(source, &alpha_deg, &mut warnings, &t, nalf_line)?;
            t.ua = ua;
            t.ua_included = incl;
            t.ua_defaulted = defaulted;
            compute_ua_defaults(&mut t, comp, cm_here);
            t.prepare(interp);
            tables.push(t);
        }
        if let Some(l) = c.peek() {
            return Err(bad(
                source,
                l.no,
                format!("unexpected content after the last table: `{}`", l.text),
            ));
        }
        Self::finish(source, interp, has_cm.unwrap_or(false), tables, warnings)
    }

    /// Parse a CSV polar: optional `#` comment lines, the header `alpha_deg,cl,cd[,cm]`, then
    /// one row per angle. UA coefficients are all computed defaults; Re is taken as 1 million.
    pub fn from_csv_str(text: &str, source: &str) -> Result<Self> {
        let text = crate::input::strip_bom(text);
        let mut header: Option<(Vec<String>, usize)> = None;
        let mut alpha_deg = Vec::new();
        let (mut cl, mut cd, mut cm) = (Vec::new(), Vec::new(), Vec::new());
        let mut last_line = 0;
        for (i, raw) in text.lines().enumerate() {
            let no = i + 1;
            last_line = no;
            let t = raw.trim();
            if t.is_empty() || t.starts_with('#') {
                continue;
            }
            let cols: Vec<&str> = t.split(',').map(str::trim).collect();
            match &header {
                None => {
                    let h: Vec<String> = cols.iter().map(|s| s.to_ascii_lowercase()).collect();
                    let ok = h.len() >= 3
                        && h[0] == "alpha_deg"
                        && h[1] == "cl"
                        && h[2] == "cd"
                        && (h.len() == 3 || (h.len() == 4 && h[3] == "cm"));
                    if !ok {
                        return Err(bad(
                            source,
                            no,
                            format!(
                                "expected the header `alpha_deg,cl,cd,cm` (cm optional), got `{t}`"
                            ),
                        ));
                    }
                    header = Some((h, no));
                }
                Some((h, _)) => {
                    if cols.len() != h.len() {
                        return Err(bad(
                            source,
                            no,
                            format!("expected {} columns, got {}: `{t}`", h.len(), cols.len()),
                        ));
                    }
                    let mut nums = [0.0; 4];
                    for (j, s) in cols.iter().enumerate() {
                        nums[j] = match s.parse::<f64>() {
                            Ok(x) if x.is_finite() => x,
                            _ => {
                                return Err(bad(
                                    source,
                                    no,
                                    format!("`{s}` is not a finite number"),
                                ))
                            }
                        };
                    }
                    alpha_deg.push((nums[0], no));
                    cl.push(nums[1]);
                    cd.push(nums[2]);
                    cm.push(nums[3]);
                }
            }
        }
        let (h, hline) = header.ok_or_else(|| {
            bad(
                source,
                last_line.max(1),
                "no header `alpha_deg,cl,cd,cm`: not a CSV polar",
            )
        })?;
        if alpha_deg.is_empty() {
            return Err(bad(
                source,
                hline,
                "missing table: no data rows after the header",
            ));
        }
        let has_cm = h.len() == 4;
        let mut warnings = Vec::new();
        let alpha: Vec<f64> = alpha_deg.iter().map(|a| a.0.to_radians()).collect();
        let mut t = PolarTable::new_raw(1.0, 0.0, alpha, cl, cd, cm);
        check_table(source, &alpha_deg, &mut warnings, &t, hline)?;
        t.ua_defaulted = vec!["all (CSV polar)".to_string()];
        compute_ua_defaults(&mut t, Computed::all(), has_cm);
        t.prepare(InterpOrder::Linear);
        Self::finish(source, InterpOrder::Linear, has_cm, vec![t], warnings)
    }

    fn finish(
        source: &str,
        interp: InterpOrder,
        has_cm: bool,
        tables: Vec<PolarTable>,
        warnings: Vec<String>,
    ) -> Result<Self> {
        for w in tables.windows(2) {
            if w[1].re_millions <= w[0].re_millions {
                return Err(Error::invalid(
                    "polar",
                    format!("{source}: with several tables, Re must increase from table to table ({} then {})", w[0].re_millions, w[1].re_millions),
                ));
            }
        }
        for t in &tables {
            let u = &t.ua;
            let vals = [
                u.alpha0, u.alpha1, u.alpha2, u.c_nalpha, u.cn1, u.cn2, u.cd0, u.cm0, u.t_f0,
                u.t_v0, u.t_p, u.t_vl,
            ];
            if vals.iter().any(|v| !v.is_finite()) {
                return Err(Error::invalid(
                    "polar",
                    format!(
                        "{source}: the UA coefficients of the table at Re = {} M are not finite",
                        t.re_millions
                    ),
                ));
            }
        }
        Ok(Self {
            source: source.to_string(),
            interp,
            has_cm,
            tables,
            warnings,
        })
    }

    /// A single-table polar built from arrays (angles in degrees, -180 to 180, increasing).
    /// UA coefficients are the computed defaults, overridden by `ua` if given.
    pub fn from_arrays(
        source: &str,
        alpha_deg: &[f64],
        cl: &[f64],
        cd: &[f64],
        cm: &[f64],
        interp: InterpOrder,
    ) -> Result<Self> {
        let n = alpha_deg.len();
        if cl.len() != n || cd.len() != n || cm.len() != n {
            return Err(Error::invalid(
                "polar",
                format!("{source}: arrays of different lengths"),
            ));
        }
        for (i, v) in alpha_deg.iter().chain(cl).chain(cd).chain(cm).enumerate() {
            if !v.is_finite() {
                return Err(Error::invalid(
                    "polar",
                    format!("{source}: value {i} is not finite"),
                ));
            }
        }
        let mut warnings = Vec::new();
        let with_no: Vec<(f64, usize)> = alpha_deg
            .iter()
            .enumerate()
            .map(|(i, a)| (*a, i + 1))
            .collect();
        let alpha: Vec<f64> = alpha_deg.iter().map(|a| a.to_radians()).collect();
        let mut t = PolarTable::new_raw(1.0, 0.0, alpha, cl.to_vec(), cd.to_vec(), cm.to_vec());
        check_table(source, &with_no, &mut warnings, &t, 1)?;
        compute_ua_defaults(&mut t, Computed::all(), true);
        t.prepare(interp);
        Self::finish(source, interp, true, vec![t], warnings)
    }

    /// The polar at Reynolds number `re_millions` (`None`: the first table, as OpenFAST's UA
    /// driver uses it).
    pub fn view(self: &Arc<Self>, re_millions: Option<f64>) -> PolarView {
        let n = self.tables.len();
        let (lo, hi, w) = match re_millions {
            None => (0, 0, 0.0),
            Some(re) if n == 1 || re <= self.tables[0].re_millions => {
                let _ = re;
                (0, 0, 0.0)
            }
            Some(re) if re >= self.tables[n - 1].re_millions => (n - 1, n - 1, 0.0),
            Some(re) => {
                let j = self
                    .tables
                    .partition_point(|t| t.re_millions <= re)
                    .clamp(1, n - 1);
                let (a, b) = (
                    self.tables[j - 1].re_millions.ln(),
                    self.tables[j].re_millions.ln(),
                );
                (j - 1, j, (re.ln() - a) / (b - a))
            }
        };
        let ua = if lo == hi {
            self.tables[lo].ua
        } else {
            UaCoefficients::lerp(&self.tables[lo].ua, &self.tables[hi].ua, w)
        };
        PolarView {
            polar: self.clone(),
            lo,
            hi,
            w,
            ua,
        }
    }
}

fn parse_bool(v: &str) -> Option<bool> {
    match v.to_ascii_lowercase().as_str() {
        "true" | "t" => Some(true),
        "false" | "f" => Some(false),
        _ => None,
    }
}

/// A polar read at one Reynolds number: coefficients and UA block interpolated between the
/// bounding tables.
#[derive(Debug, Clone, PartialEq)]
pub struct PolarView {
    polar: Arc<Polar>,
    lo: usize,
    hi: usize,
    w: f64,
    /// The (interpolated) UA coefficients.
    pub ua: UaCoefficients,
}

impl PolarView {
    /// The polar.
    pub fn polar(&self) -> &Polar {
        &self.polar
    }

    /// Whether the polar has a Cm column.
    pub fn has_cm(&self) -> bool {
        self.polar.has_cm
    }

    /// Static coefficients at `alpha` (rad).
    #[inline]
    pub fn coefs(&self, alpha: f64) -> Coefs {
        let a = self.polar.tables[self.lo].coefs(alpha);
        if self.lo == self.hi {
            return a;
        }
        let b = self.polar.tables[self.hi].coefs(alpha);
        let w = self.w;
        Coefs {
            cl: a.cl + w * (b.cl - a.cl),
            cd: a.cd + w * (b.cd - a.cd),
            cm: a.cm + w * (b.cm - a.cm),
        }
    }

    /// Normal-force coefficient of the table, `Cl cos(alpha) + (Cd - Cd0) sin(alpha)`.
    pub fn cn(&self, alpha: f64) -> f64 {
        let c = self.coefs(alpha);
        c.cl * alpha.cos() + (c.cd - self.ua.cd0) * alpha.sin()
    }

    /// Separation point inverted from the table at `alpha` (rad) with slope `cn_alpha` (1/rad)
    /// and zero-lift angle `alpha0` (rad): `(2 sqrt(Cn / (Cn_alpha (alpha - alpha0))) - 1)^2`
    /// clipped to `[0, 1]` (see the module documentation).
    pub fn f_static(&self, alpha: f64, cn_alpha: f64, alpha0: f64) -> f64 {
        let a = add_or_sub_2pi(alpha0, wrap_pi(alpha));
        let d = cn_alpha * (a - alpha0);
        let cn = self.cn(a);
        let r = if cn_alpha == 0.0 || (a - alpha0).abs() < 1e-12 || cn == 0.0 {
            0.0
        } else {
            (cn / d).max(0.0)
        };
        ((2.0 * r.sqrt() - 1.0).powi(2)).min(1.0)
    }
}

/// The classic Beddoes–Leishman parameters fitted to a polar (see [`fit_classic`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ClassicFit {
    /// Zero-lift angle (deg): zero crossing of the table's Cn nearest the minimum-drag angle.
    pub alpha0_deg: f64,
    /// Normal-force slope (1/rad): least squares through `(alpha0, 0)` over the attached range.
    pub cn_alpha_per_rad: f64,
    /// Kirchhoff break angle `alpha1` above `alpha0` (deg), where `f = 0.7`.
    pub alpha1_deg: f64,
    /// Kirchhoff constant `S1` (deg), below the break.
    pub s1_deg: f64,
    /// Kirchhoff constant `S2` (deg), above the break.
    pub s2_deg: f64,
    /// RMS error of the Kirchhoff fit of `f` over the fitted range.
    pub f_rms_error: f64,
    /// Estimate of the critical normal force `Cn1`: the table's Cn at `alpha1` (static stall
    /// onset of the fitted separation law).
    pub cn1_estimate: f64,
    /// Moment constants `K0, K1, K2` of `Cm - Cm0 = Cn_alpha (alpha - alpha0) (K0 + K1 (1 - f)
    /// + K2 sin(pi f^2))`, least squares over the fitted range (zeros without a Cm column).
    pub k: [f64; 3],
    /// Moment at zero lift `Cm0` (the table's Cm at `alpha0`).
    pub cm0: f64,
    /// Drag at zero lift (the table's Cd at `alpha0`).
    pub cd0: f64,
    /// Fitted range of angles `[alpha0, alpha0 + span]` (deg).
    pub range_deg: [f64; 2],
}

/// Kirchhoff separation law with break `a1` and constants `s1`, `s2` (all deg), in the angle
/// above the zero-lift angle `x = alpha - alpha0` (deg), symmetric in `x`.
pub fn kirchhoff(x_deg: f64, a1: f64, s1: f64, s2: f64) -> f64 {
    let x = x_deg.abs();
    if x <= a1 {
        1.0 - 0.3 * ((x - a1) / s1).exp()
    } else {
        0.04 + 0.66 * ((a1 - x) / s2).exp()
    }
}

fn golden(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64, iters: usize) -> f64 {
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let mut c = b - g * (b - a);
    let mut d = a + g * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..iters {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = f(d);
        }
    }
    0.5 * (a + b)
}

/// Fit the classic Beddoes–Leishman parameters to the polar at `view`: `alpha0`, `Cn_alpha`,
/// the Kirchhoff law `alpha1, S1, S2` of the separation point inverted from the table, the Cn1
/// estimate and the moment constants. The separation law is fitted over `alpha0` to
/// `alpha0 + 30 deg` (positive stall), on a 0.1 deg grid.
pub fn fit_classic(view: &PolarView) -> ClassicFit {
    let t = &view.polar.tables[view.lo];
    // alpha0: zero crossing of Cn (with the UA block's Cd0) nearest the minimum-drag angle.
    let deg = |r: f64| r.to_degrees();
    let lim = 20f64.to_radians();
    let i_min = (0..t.alpha.len())
        .filter(|&i| t.alpha[i].abs() <= lim)
        .min_by(|&a, &b| t.cd[a].total_cmp(&t.cd[b]))
        .unwrap_or(0);
    let a_cdmin = t.alpha[i_min];
    let mut alpha0 = view.ua.alpha0;
    let mut best = f64::INFINITY;
    let mut x = a_cdmin - 15f64.to_radians();
    while x < a_cdmin + 15f64.to_radians() {
        let h = 0.01f64.to_radians();
        let (c0, c1) = (view.cn(x), view.cn(x + h));
        if c0 <= 0.0 && c1 > 0.0 {
            let z = x + h * (-c0) / (c1 - c0);
            if (z - a_cdmin).abs() < best {
                best = (z - a_cdmin).abs();
                alpha0 = z;
            }
        }
        x += h;
    }
    // Cn_alpha: least squares through (alpha0, 0) over alpha0 - 2 .. alpha0 + 6 deg.
    let (mut sxy, mut sxx) = (0.0, 0.0);
    let mut k: f64 = -2.0;
    while k <= 6.0 + 1e-9 {
        let dx = k.to_radians();
        let y = view.cn(alpha0 + dx);
        sxy += dx * y;
        sxx += dx * dx;
        k += 0.1;
    }
    let cn_alpha = if sxx > 0.0 { sxy / sxx } else { 2.0 * PI };
    // f on a 0.1 deg grid above alpha0.
    let span = 30.0;
    let xs: Vec<f64> = (1..=(span * 10.0) as usize)
        .map(|i| i as f64 * 0.1)
        .collect();
    let fs: Vec<f64> = xs
        .iter()
        .map(|&x| view.f_static(alpha0 + x.to_radians(), cn_alpha, alpha0))
        .collect();
    let sse = |a1: f64, s: f64, upper: bool| -> f64 {
        xs.iter()
            .zip(&fs)
            .filter(|(x, _)| if upper { **x > a1 } else { **x <= a1 })
            .map(|(&x, &f)| {
                let m = if upper {
                    0.04 + 0.66 * ((a1 - x) / s).exp()
                } else {
                    1.0 - 0.3 * ((x - a1) / s).exp()
                };
                (f - m).powi(2)
            })
            .sum()
    };
    let fit_at = |a1: f64| -> (f64, f64, f64) {
        let s1 = golden(|s| sse(a1, s, false), 0.05, 30.0, 80);
        let s2 = golden(|s| sse(a1, s, true), 0.05, 30.0, 80);
        (sse(a1, s1, false) + sse(a1, s2, true), s1, s2)
    };
    let mut best = (f64::INFINITY, 10.0, 3.0, 2.0);
    let mut a1 = 1.0;
    while a1 <= span - 1.0 {
        let (e, s1, s2) = fit_at(a1);
        if e < best.0 {
            best = (e, a1, s1, s2);
        }
        a1 += 0.25;
    }
    let a1 = golden(|a| fit_at(a).0, (best.1 - 0.25).max(0.5), best.1 + 0.25, 40);
    let (e, s1, s2) = fit_at(a1);
    let f_rms = (e / xs.len() as f64).sqrt();
    let alpha1 = alpha0 + a1.to_radians();
    let cn1 = view.cn(alpha1);
    let cm0 = view.coefs(alpha0).cm;
    let cd0 = view.coefs(alpha0).cd;
    // Moment constants, linear least squares (m = 2) where the attached normal force is not tiny.
    let mut kk = [0.0; 3];
    if view.has_cm() {
        let mut ata = nalgebra::Matrix3::<f64>::zeros();
        let mut atb = nalgebra::Vector3::<f64>::zeros();
        for &x in &xs {
            if x < 1.0 {
                continue;
            }
            let a = alpha0 + x.to_radians();
            let f = kirchhoff(x, a1, s1, s2);
            let cnc = cn_alpha * x.to_radians();
            let row = nalgebra::Vector3::new(cnc, cnc * (1.0 - f), cnc * (PI * f * f).sin());
            let y = view.coefs(a).cm - cm0;
            ata += row * row.transpose();
            atb += row * y;
        }
        if let Some(sol) = ata.lu().solve(&atb) {
            if sol.iter().all(|v| v.is_finite()) {
                kk = [sol[0], sol[1], sol[2]];
            }
        }
    }
    ClassicFit {
        alpha0_deg: deg(alpha0),
        cn_alpha_per_rad: cn_alpha,
        alpha1_deg: a1,
        s1_deg: s1,
        s2_deg: s2,
        f_rms_error: f_rms,
        cn1_estimate: cn1,
        k: kk,
        cm0,
        cd0,
        range_deg: [deg(alpha0), deg(alpha0) + span],
    }
}

/// One row of the polar report: the table and the derived quantities at one angle.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PolarRow {
    /// Angle of attack (deg).
    pub alpha_deg: f64,
    /// Lift.
    pub cl: f64,
    /// Drag.
    pub cd: f64,
    /// Moment about the quarter chord.
    pub cm: f64,
    /// Normal force `Cl cos(alpha) + (Cd - Cd0) sin(alpha)`.
    pub cn: f64,
    /// Separation point inverted from the table (with the fitted `Cn_alpha` and `alpha0`).
    pub f_table: f64,
    /// Fitted Kirchhoff law at this angle.
    pub f_fit: f64,
}

/// What `stallflutter polar` reports: the table, the UA block, the derived Cn and f, the fit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PolarReport {
    /// Source file.
    pub source: String,
    /// Interpolation order.
    pub interp: InterpOrder,
    /// Number of tables in the file.
    pub tables: usize,
    /// Reynolds number of the table reported (millions).
    pub re_millions: f64,
    /// UA coefficients of that table (file values and computed defaults).
    pub ua: UaCoefficients,
    /// UA coefficients that were computed or defaulted.
    pub ua_defaulted: Vec<String>,
    /// The classic BL fit.
    pub fit: ClassicFit,
    /// The table's rows with Cn and f (the table's own angles).
    pub rows: Vec<PolarRow>,
    /// Non-fatal findings.
    pub warnings: Vec<String>,
}

/// The report of a polar at the table of index `table` (0-based).
pub fn report(polar: &Arc<Polar>, table: usize) -> Result<PolarReport> {
    if table >= polar.tables.len() {
        return Err(Error::invalid(
            "table",
            format!(
                "the polar has {} tables, asked for table {}",
                polar.tables.len(),
                table + 1
            ),
        ));
    }
    let t = &polar.tables[table];
    let view = polar.view(Some(t.re_millions));
    let fit = fit_classic(&view);
    let (ca, a0) = (fit.cn_alpha_per_rad, fit.alpha0_deg.to_radians());
    let rows = t
        .alpha
        .iter()
        .enumerate()
        .map(|(i, &a)| PolarRow {
            alpha_deg: a.to_degrees(),
            cl: t.cl[i],
            cd: t.cd[i],
            cm: t.cm[i],
            cn: t.cl[i] * a.cos() + (t.cd[i] - view.ua.cd0) * a.sin(),
            f_table: view.f_static(a, ca, a0),
            f_fit: kirchhoff(
                a.to_degrees() - fit.alpha0_deg,
                fit.alpha1_deg,
                fit.s1_deg,
                fit.s2_deg,
            ),
        })
        .collect();
    Ok(PolarReport {
        source: polar.source.clone(),
        interp: polar.interp,
        tables: polar.tables.len(),
        re_millions: t.re_millions,
        ua: t.ua,
        ua_defaulted: t.ua_defaulted.clone(),
        fit,
        rows,
        warnings: polar.warnings.clone(),
    })
}

/// The separation law of the 12-state model taken from a polar (issue 12): `f(alpha)` inverted
/// from the table ([`PolarView::f_static`]) and the moment's centre-of-pressure offset
/// `x_cp = (Cm - Cm0) / (Cn_alpha (alpha - alpha0))` of the table, looked up at the angle whose
/// static separation point equals the model's `f`.
///
/// * `f(alpha; alpha_1)`: the Kirchhoff law depends on `|alpha| - alpha_1`, so the model's shift
///   of the break angle in the vortex phase (`alpha_1 -> alpha_1 - d`) becomes a shift of the
///   table's angle away from `alpha0` by `d`.
/// * `x_cp(f)`: on each side of `alpha0` the table's `f` is made non-increasing away from
///   `alpha0` (running minimum, sampled every 0.005 deg up to 90 deg) and `x_cp` is
///   interpolated in `f`; on a plateau of `f` (e.g. `f = 1` over the attached range) the sample
///   farthest from `alpha0` is used. For a table built from the Kirchhoff fit both reduce to
///   the fit's laws (tested to 1e-6 on the NACA 0012 frames).
#[derive(Debug, Clone, PartialEq)]
pub struct TableSeparation {
    view: PolarView,
    cn_alpha: f64,
    alpha0: f64,
    alpha1_deg: f64,
    cm0: f64,
    /// `(f, x_cp)` samples above and below `alpha0`, `f` non-increasing.
    branches: [Vec<(f64, f64)>; 2],
}

impl TableSeparation {
    /// The separation law of `view` for the model's `cn_alpha` (1/rad), zero-lift angle
    /// `alpha0` (rad), static break angle `alpha1_deg` (deg, measured from `alpha0`) and `cm0`.
    pub fn new(view: PolarView, cn_alpha: f64, alpha0: f64, alpha1_deg: f64, cm0: f64) -> Self {
        let h = 0.005f64.to_radians();
        let kmax = (90.0 / 0.005) as usize;
        let mut branches = [Vec::with_capacity(kmax), Vec::with_capacity(kmax)];
        for (b, side) in [(0usize, 1.0), (1, -1.0)] {
            let mut fmin = f64::INFINITY;
            for k in 1..=kmax {
                let d = side * k as f64 * h;
                let a = alpha0 + d;
                let f = view.f_static(a, cn_alpha, alpha0);
                fmin = fmin.min(f);
                let xcp = (view.coefs(a).cm - cm0) / (cn_alpha * d);
                branches[b].push((fmin, xcp));
            }
        }
        Self {
            view,
            cn_alpha,
            alpha0,
            alpha1_deg,
            cm0,
            branches,
        }
    }

    /// Separation point at `alpha_rel = alpha - alpha0` (rad) with the model's current break
    /// angle `alpha1_deg` (deg).
    #[inline]
    pub fn f(&self, alpha_rel: f64, alpha1_deg: f64) -> f64 {
        let shift = (self.alpha1_deg - alpha1_deg).to_radians();
        let a = if alpha_rel >= 0.0 {
            alpha_rel + shift
        } else {
            alpha_rel - shift
        };
        self.view
            .f_static(self.alpha0 + a, self.cn_alpha, self.alpha0)
    }

    /// Centre-of-pressure offset `x_cp` for separation point `f` on the side of `alpha0` given
    /// by `positive` (the sign of `alpha_E - alpha0`).
    #[inline]
    pub fn xcp(&self, f: f64, positive: bool) -> f64 {
        let br = &self.branches[if positive { 0 } else { 1 }];
        // Number of samples with f_env >= f: the last of them is the one farthest from alpha0.
        let j = br.partition_point(|p| p.0 >= f);
        if j == 0 {
            return br[0].1;
        }
        if j >= br.len() {
            return br[br.len() - 1].1;
        }
        let (a, b) = (br[j - 1], br[j]);
        let span = a.0 - b.0;
        if span <= 0.0 {
            return a.1;
        }
        a.1 + (a.0 - f) / span * (b.1 - a.1)
    }

    /// The zero-lift moment used.
    pub fn cm0(&self) -> f64 {
        self.cm0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn simple(extra: &str) -> String {
        format!(
            "! comment\n\"DEFAULT\" InterpOrd\n1 NonDimArea\n0 NumCoords\n1 NumTabs\n0.75 Re\n0 UserProp\nFalse InclUAdata\n{extra}"
        )
    }

    fn table(rows: &[(f64, f64, f64, f64)]) -> String {
        let mut s = format!("{} NumAlf\n", rows.len());
        for r in rows {
            s += &format!("{} {} {} {}\n", r.0, r.1, r.2, r.3);
        }
        s
    }

    fn flat_plate() -> Vec<(f64, f64, f64, f64)> {
        (-36..=36)
            .map(|i| {
                let a = 5.0 * i as f64;
                let r = a.to_radians();
                (a, (2.0 * r).sin(), 0.01 + (r.sin()).powi(2), 0.0)
            })
            .collect()
    }

    #[test]
    fn linear_interpolation_wraps_and_matches_nodes() {
        let p = Polar::from_airfoilinfo_str(&simple(&table(&flat_plate())), "t").unwrap();
        let v = Arc::new(p).view(None);
        let c = v.coefs(10f64.to_radians());
        assert!((c.cl - (20f64.to_radians()).sin()).abs() < 1e-12);
        let mid = v.coefs(12.5f64.to_radians());
        let lin = 0.5 * ((20f64.to_radians()).sin() + (30f64.to_radians()).sin());
        assert!((mid.cl - lin).abs() < 1e-12);
        let w = v.coefs((12.5f64 + 360.0).to_radians());
        assert!((w.cl - mid.cl).abs() < 1e-12);
    }

    #[test]
    fn bad_files_name_the_line() {
        let mut rows = flat_plate();
        rows.swap(3, 4);
        let e = Polar::from_airfoilinfo_str(&simple(&table(&rows)), "t")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 14") && e.contains("increase"), "{e}");
        let rows: Vec<_> = flat_plate()
            .into_iter()
            .filter(|r| r.0.abs() <= 90.0)
            .collect();
        let e = Polar::from_airfoilinfo_str(&simple(&table(&rows)), "t")
            .unwrap_err()
            .to_string();
        assert!(e.contains("-180") && e.contains("line 10"), "{e}");
        let mut txt = simple(&table(&flat_plate()));
        txt = txt.replace("0.01 0", "nan 0");
        let e = Polar::from_airfoilinfo_str(&txt, "t")
            .unwrap_err()
            .to_string();
        assert!(e.contains("not a finite number"), "{e}");
        let e = Polar::from_airfoilinfo_str(&simple(""), "t")
            .unwrap_err()
            .to_string();
        assert!(e.contains("NumAlf") && e.contains("end of file"), "{e}");
        let short = simple(&table(&flat_plate())[..200]);
        let e = Polar::from_airfoilinfo_str(&short, "t")
            .unwrap_err()
            .to_string();
        assert!(e.contains("line"), "{e}");
    }

    #[test]
    fn cubic_spline_interpolates_a_cubic_exactly_inside() {
        let x: Vec<f64> = (0..20).map(|i| i as f64 * 0.3).collect();
        let y: Vec<f64> = x.iter().map(|v| v * 2.0 + 1.0).collect();
        let m = natural_spline(&x, &y);
        assert!(m.iter().all(|v| v.abs() < 1e-12));
    }
}
