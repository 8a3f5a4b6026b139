//! Response metrics of a time history: settled-window statistics, cycle amplitudes, envelope
//! growth rate, dominant frequency and the response class.
//!
//! The summary is computed over the last `settle_fraction` of the run. Cycles are delimited by
//! upward crossings of the window mean of the pitch signal (with a hysteresis band of 10 % of
//! the half range, so small super-harmonic wiggles do not count as cycles). The envelope growth
//! rate `sigma` (1/s) is the least-squares slope of `ln(peak-to-peak)` over the cycles. Classes:
//!
//! * `diverging` – the run stopped on a non-finite state or a displacement limit;
//! * `decaying` – at rest (pitch and plunge peak-to-peak below 1e-6 deg / 1e-6 mm), or the
//!   envelope shrinks by more than 5 % over the window (`sigma * T < -0.05`) and fewer than
//!   20 % of the cycles are larger than the one before;
//! * `growing` – the envelope grows by more than 5 % over the window with more than 80 % of
//!   the cycles larger than the one before (not yet settled; run longer);
//! * `lco` – the envelope is steady and the cycle amplitudes repeat with a period of 1 to 4
//!   cycles within 3 %;
//! * `irregular` – steady envelope but no such repetition (or too few cycles to tell).

use crate::integrate::TimeSeries;
use realfft::RealFftPlanner;
use serde::{Deserialize, Serialize};

/// Class of a response.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ResponseClass {
    /// Decays to an equilibrium.
    Decaying,
    /// Limit-cycle oscillation.
    Lco,
    /// Envelope still growing at the end of the run.
    Growing,
    /// Unbounded (stopped).
    Diverging,
    /// Bounded, not periodic within the window.
    Irregular,
}

impl ResponseClass {
    /// Lower-case name as used in JSON and CSV.
    pub fn as_str(self) -> &'static str {
        match self {
            ResponseClass::Decaying => "decaying",
            ResponseClass::Lco => "lco",
            ResponseClass::Growing => "growing",
            ResponseClass::Diverging => "diverging",
            ResponseClass::Irregular => "irregular",
        }
    }
}

/// Summary of the settled part of a response.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Response class.
    pub response: ResponseClass,
    /// Start and end of the summary window (s).
    pub window_s: [f64; 2],
    /// Mean structural pitch (deg).
    pub pitch_mean_deg: f64,
    /// Peak-to-peak structural pitch (deg).
    pub pitch_pp_deg: f64,
    /// Maximum structural pitch (deg).
    pub pitch_max_deg: f64,
    /// Minimum structural pitch (deg).
    pub pitch_min_deg: f64,
    /// Mean plunge (mm).
    pub plunge_mean_mm: f64,
    /// Peak-to-peak plunge (mm).
    pub plunge_pp_mm: f64,
    /// Maximum plunge (mm).
    pub plunge_max_mm: f64,
    /// Minimum plunge (mm).
    pub plunge_min_mm: f64,
    /// Dominant frequency of the pitch signal (Hz), if it oscillates.
    pub frequency_hz: Option<f64>,
    /// Envelope growth rate `sigma` (1/s), if at least three cycles were found.
    pub growth_rate_per_s: Option<f64>,
    /// Number of complete cycles in the window.
    pub cycles: usize,
}

fn stats(x: &[f64]) -> (f64, f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    let mut sum = 0.0;
    for &v in x {
        lo = lo.min(v);
        hi = hi.max(v);
        sum += v;
    }
    (sum / x.len().max(1) as f64, hi, lo)
}

/// One detected cycle: mid time (s), period (s), peak-to-peak.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cycle {
    /// Mid time of the cycle (s).
    pub t_mid: f64,
    /// Period (s).
    pub period: f64,
    /// Peak-to-peak value within the cycle.
    pub pp: f64,
}

/// Cycles of `x(t)` delimited by upward crossings of its mean (hysteresis 10 % of half range).
pub fn cycles(t: &[f64], x: &[f64]) -> Vec<Cycle> {
    let (mean, hi, lo) = stats(x);
    let band = 0.1 * 0.5 * (hi - lo);
    let mut out = Vec::new();
    if band.is_nan() || band <= 0.0 {
        return out;
    }
    let mut armed = false;
    let mut last: Option<(f64, usize)> = None;
    for i in 1..x.len() {
        let s0 = x[i - 1] - mean;
        let s1 = x[i] - mean;
        if s1 < -band {
            armed = true;
        }
        if armed && s0 < 0.0 && s1 >= 0.0 {
            let tc = t[i - 1] + (t[i] - t[i - 1]) * (-s0) / (s1 - s0);
            if let Some((tp, ip)) = last {
                let (_, h, l) = stats(&x[ip..=i]);
                out.push(Cycle {
                    t_mid: 0.5 * (tp + tc),
                    period: tc - tp,
                    pp: h - l,
                });
            }
            last = Some((tc, i));
            armed = false;
        }
    }
    out
}

/// Least-squares slope of `ln(pp)` against time over the cycles (1/s).
pub fn growth_rate(cyc: &[Cycle]) -> Option<f64> {
    if cyc.len() < 3 || cyc.iter().any(|c| c.pp <= 0.0) {
        return None;
    }
    let n = cyc.len() as f64;
    let mt = cyc.iter().map(|c| c.t_mid).sum::<f64>() / n;
    let ml = cyc.iter().map(|c| c.pp.ln()).sum::<f64>() / n;
    let mut sxy = 0.0;
    let mut sxx = 0.0;
    for c in cyc {
        let dt = c.t_mid - mt;
        sxy += dt * (c.pp.ln() - ml);
        sxx += dt * dt;
    }
    (sxx > 0.0).then(|| sxy / sxx)
}

/// Dominant frequency (Hz) of a uniformly sampled signal at sample rate `fs` (Hz): peak of
/// the Hann-windowed, 4x zero-padded periodogram with Gaussian (log-parabolic)
/// interpolation. `None` for a constant signal.
pub fn dominant_frequency(x: &[f64], fs: f64) -> Option<f64> {
    let n = x.len();
    if n < 8 {
        return None;
    }
    let (mean, hi, lo) = stats(x);
    if (hi - lo).is_nan() || hi - lo <= 0.0 {
        return None;
    }
    let nfft = (4 * n).next_power_of_two();
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(nfft);
    let mut buf = fft.make_input_vec();
    for (i, &v) in x.iter().enumerate() {
        let w = 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / (n - 1) as f64).cos();
        buf[i] = (v - mean) * w;
    }
    let mut spec = fft.make_output_vec();
    fft.process(&mut buf, &mut spec).ok()?;
    let mag: Vec<f64> = spec.iter().map(|c| c.norm_sqr()).collect();
    let (k, _) = mag
        .iter()
        .enumerate()
        .skip(1)
        .take(mag.len().saturating_sub(2))
        .fold(
            (1, f64::NEG_INFINITY),
            |acc, (i, &m)| if m > acc.1 { (i, m) } else { acc },
        );
    let df = fs / nfft as f64;
    let (a, b, c) = (mag[k - 1], mag[k], mag[k + 1]);
    let off = if a > 0.0 && b > 0.0 && c > 0.0 {
        let (la, lb, lc) = (a.ln(), b.ln(), c.ln());
        let den = la - 2.0 * lb + lc;
        if den != 0.0 {
            0.5 * (la - lc) / den
        } else {
            0.0
        }
    } else {
        0.0
    };
    Some((k as f64 + off) * df)
}

/// One-sided power spectral density by Welch's method: Hann-windowed segments of `nperseg`
/// samples with 50 % overlap, mean removed per segment, density scaling (unit²/Hz) so that
/// `sum(psd) * df` equals the signal's variance (Parseval). Returns `(frequencies Hz, psd)`.
/// If the signal is shorter than `nperseg`, one segment of the whole signal is used.
pub fn welch(x: &[f64], fs: f64, nperseg: usize) -> (Vec<f64>, Vec<f64>) {
    let n = x.len();
    let m = nperseg.min(n).max(2);
    let step = (m / 2).max(1);
    let win: Vec<f64> = (0..m)
        .map(|i| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * i as f64 / m as f64).cos())
        .collect();
    let wss: f64 = win.iter().map(|w| w * w).sum();
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(m);
    let mut acc = vec![0.0; m / 2 + 1];
    let mut segs = 0usize;
    let mut start = 0;
    let mut buf = fft.make_input_vec();
    let mut spec = fft.make_output_vec();
    while start + m <= n {
        let seg = &x[start..start + m];
        let mean = seg.iter().sum::<f64>() / m as f64;
        for i in 0..m {
            buf[i] = (seg[i] - mean) * win[i];
        }
        if fft.process(&mut buf, &mut spec).is_ok() {
            for (a, c) in acc.iter_mut().zip(spec.iter()) {
                *a += c.norm_sqr();
            }
            segs += 1;
        }
        start += step;
    }
    let scale = 1.0 / (fs * wss * segs.max(1) as f64);
    let last = m / 2;
    let psd: Vec<f64> = acc
        .iter()
        .enumerate()
        .map(|(k, a)| {
            // One-sided: double all bins but DC and (for even m) Nyquist.
            let two = if k == 0 || (m % 2 == 0 && k == last) {
                1.0
            } else {
                2.0
            };
            a * scale * two
        })
        .collect();
    let freqs = (0..psd.len()).map(|k| k as f64 * fs / m as f64).collect();
    (freqs, psd)
}

/// Dynamic-stall events in a time series after time `t_from` (s): the incidence (deg) and the
/// angle of attack (deg) at each start of the vortex-shedding phase and of the reattachment
/// phase.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct StallEvents {
    /// Incidence at each vortex-shedding onset (deg).
    pub vortex_incidence_deg: Vec<f64>,
    /// Angle of attack at each vortex-shedding onset (deg).
    pub vortex_alpha_deg: Vec<f64>,
    /// Incidence at each reattachment start (deg).
    pub reattachment_incidence_deg: Vec<f64>,
    /// Angle of attack at each reattachment start (deg).
    pub reattachment_alpha_deg: Vec<f64>,
}

/// Collect the stall events of `ts` after `t_from` (s).
pub fn stall_events(ts: &TimeSeries, t_from: f64) -> StallEvents {
    let mut ev = StallEvents::default();
    for i in 1..ts.len() {
        if ts.t[i] < t_from || ts.phase[i] == ts.phase[i - 1] {
            continue;
        }
        match ts.phase[i] {
            1 => {
                ev.vortex_incidence_deg.push(ts.incidence_deg[i]);
                ev.vortex_alpha_deg.push(ts.alpha_deg[i]);
            }
            2 => {
                ev.reattachment_incidence_deg.push(ts.incidence_deg[i]);
                ev.reattachment_alpha_deg.push(ts.alpha_deg[i]);
            }
            _ => {}
        }
    }
    ev
}

/// Summarise a time series over its last `settle_fraction`.
pub fn summarize(ts: &TimeSeries, settle_fraction: f64, diverged: bool) -> Summary {
    let n = ts.len();
    let start = ((1.0 - settle_fraction.clamp(0.0, 1.0)) * n as f64).floor() as usize;
    let start = start.min(n.saturating_sub(2));
    let t = &ts.t[start..];
    let p = &ts.pitch_deg[start..];
    let h = &ts.plunge_mm[start..];
    let (pm, ph, pl) = stats(p);
    let (hm, hh, hl) = stats(h);
    let fs = if t.len() > 1 {
        (t.len() - 1) as f64 / (t[t.len() - 1] - t[0])
    } else {
        1.0
    };
    let cyc = cycles(t, p);
    let sigma = growth_rate(&cyc);
    let frequency = dominant_frequency(p, fs);
    let response = classify(diverged, ph - pl, hh - hl, p, &cyc, sigma);
    Summary {
        response,
        window_s: [
            t.first().copied().unwrap_or(0.0),
            t.last().copied().unwrap_or(0.0),
        ],
        pitch_mean_deg: pm,
        pitch_pp_deg: ph - pl,
        pitch_max_deg: ph,
        pitch_min_deg: pl,
        plunge_mean_mm: hm,
        plunge_pp_mm: hh - hl,
        plunge_max_mm: hh,
        plunge_min_mm: hl,
        frequency_hz: frequency,
        growth_rate_per_s: sigma,
        cycles: cyc.len(),
    }
}

fn classify(
    diverged: bool,
    pitch_pp: f64,
    plunge_pp: f64,
    p: &[f64],
    cyc: &[Cycle],
    sigma: Option<f64>,
) -> ResponseClass {
    if diverged {
        return ResponseClass::Diverging;
    }
    if pitch_pp < 1e-6 && plunge_pp < 1e-6 {
        // At rest to within 1e-6 deg / mm: what remains is rounding noise.
        return ResponseClass::Decaying;
    }
    let (Some(sigma), true) = (sigma, cyc.len() >= 3) else {
        // Not oscillating: decaying if the second half moves much less than the first.
        let mid = p.len() / 2;
        let (_, h1, l1) = stats(&p[..mid]);
        let (_, h2, l2) = stats(&p[mid..]);
        return if (h2 - l2) < 0.5 * (h1 - l1) {
            ResponseClass::Decaying
        } else {
            ResponseClass::Irregular
        };
    };
    let span = cyc[cyc.len() - 1].t_mid - cyc[0].t_mid;
    let change = sigma * span;
    // Fraction of cycles whose amplitude exceeds the previous one's: a monotone envelope.
    let ups = cyc.windows(2).filter(|w| w[1].pp > w[0].pp).count() as f64 / (cyc.len() - 1) as f64;
    if change < -0.05 && ups < 0.2 {
        return ResponseClass::Decaying;
    }
    if change > 0.05 && ups > 0.8 {
        return ResponseClass::Growing;
    }
    let mean_pp = cyc.iter().map(|c| c.pp).sum::<f64>() / cyc.len() as f64;
    let mean_period = cyc.iter().map(|c| c.period).sum::<f64>() / cyc.len() as f64;
    if change.abs() <= 0.05 {
        for m in 1..=4 {
            if cyc.len() > 2 * m {
                let worst = (0..cyc.len() - m)
                    .map(|k| (cyc[k].pp - cyc[k + m].pp).abs())
                    .fold(0.0, f64::max);
                let period_worst = (0..cyc.len() - m)
                    .map(|k| (cyc[k].period - cyc[k + m].period).abs())
                    .fold(0.0, f64::max);
                if worst < 0.03 * mean_pp && period_worst < 0.03 * mean_period {
                    return ResponseClass::Lco;
                }
            }
        }
    }
    ResponseClass::Irregular
}

#[cfg(test)]
mod tests {
    use super::*;

    fn series(f: impl Fn(f64) -> f64, dt: f64, n: usize) -> TimeSeries {
        let mut ts = TimeSeries::default();
        for i in 0..n {
            let t = i as f64 * dt;
            ts.t.push(t);
            ts.pitch_deg.push(f(t));
            ts.plunge_mm.push(0.5 * f(t));
        }
        ts
    }

    #[test]
    fn pure_sine_gives_lco_with_exact_frequency_and_amplitude() {
        let ts = series(
            |t| 3.0 * (2.0 * std::f64::consts::PI * 3.38 * t).sin(),
            1e-3,
            20_000,
        );
        let s = summarize(&ts, 0.5, false);
        assert_eq!(s.response, ResponseClass::Lco);
        assert!(
            (s.frequency_hz.unwrap() - 3.38).abs() < 2e-3,
            "{:?}",
            s.frequency_hz
        );
        assert!((s.pitch_pp_deg - 6.0).abs() < 1e-3);
        assert!(s.growth_rate_per_s.unwrap().abs() < 1e-3);
    }

    #[test]
    fn welch_satisfies_parseval_and_finds_a_sine() {
        let fs = 200.0;
        let x: Vec<f64> = (0..40_000)
            .map(|i| {
                let t = i as f64 / fs;
                2.0 * (2.0 * std::f64::consts::PI * 3.375 * t).sin()
                    + 0.5 * (2.0 * std::f64::consts::PI * 10.125 * t).cos()
            })
            .collect();
        let (f, p) = welch(&x, fs, 4096);
        let df = f[1] - f[0];
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / x.len() as f64;
        // Parseval with a Hann window: integrated PSD equals the variance (2 + 0.125) to 1 %.
        let integral: f64 = p.iter().sum::<f64>() * df;
        assert!((integral - var).abs() / var < 0.01, "{integral} vs {var}");
        let k = p
            .iter()
            .enumerate()
            .fold(0, |b, (i, &v)| if v > p[b] { i } else { b });
        // Peak within one bin (df = 0.049 Hz) of 3.375 Hz.
        assert!((f[k] - 3.375).abs() <= df, "{}", f[k]);
    }

    #[test]
    fn damped_sine_is_decaying_with_its_decay_rate() {
        let ts = series(
            |t| (-0.3 * t).exp() * (2.0 * std::f64::consts::PI * 2.0 * t).cos(),
            1e-3,
            20_000,
        );
        let s = summarize(&ts, 0.5, false);
        assert_eq!(s.response, ResponseClass::Decaying);
        assert!((s.growth_rate_per_s.unwrap() + 0.3).abs() < 0.01);
    }

    #[test]
    fn growing_sine_is_growing_and_noise_like_signal_is_irregular() {
        let ts = series(
            |t| (0.1 * t).exp() * (2.0 * std::f64::consts::PI * 2.0 * t).sin(),
            1e-3,
            20_000,
        );
        assert_eq!(summarize(&ts, 0.5, false).response, ResponseClass::Growing);
        let irr = series(
            |t| {
                (2.0 * std::f64::consts::PI * t).sin()
                    + (2.0 * std::f64::consts::PI * t * 2f64.sqrt()).sin()
            },
            1e-3,
            40_000,
        );
        assert_eq!(
            summarize(&irr, 0.5, false).response,
            ResponseClass::Irregular
        );
    }
}
