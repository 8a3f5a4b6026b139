//! OpenFAST UnsteadyAero driver files (`.dvr`): the prescribed motion of `SimMod = 1` (and a
//! time series, `SimMod = 2`), run with the library's UnsteadyAero models
//! ([`crate::aero::openfast_ua`]), and OpenFAST's text output format (`.out`): writing it with
//! the same channel names, units and rows, reading it back, and comparing two of them.
//!
//! # Kinematics of `SimMod = 1`
//!
//! `StepsPerCycle` steps per cycle of `Frequency` Hz, `NCycles` cycles, `dt = 1/(Frequency
//! StepsPerCycle)`; row `n = 1..N` is at `t = (n - 1) dt` with the phase
//! `phi = 2 pi (n + Phase - 1)/StepsPerCycle`. The reference (mid-chord) pitch is
//! `alpha_ref = Mean + Amplitude sin(phi)` and its rate `omega = Amplitude cos(phi) 2 pi /
//! (StepsPerCycle dt)` (rad/s). With the aerodynamic centre a distance `d = d_34/2` chord
//! ahead of the reference point (`d_34 = 0.5`), the velocity at the aerodynamic centre in the
//! airfoil frame is `v_ac = (U sin alpha_ref - omega d c, U cos alpha_ref)`; the model's inputs
//! are `alpha = atan2(v_ac)` (channel `Alpha`) and the speed at the 3/4-chord point,
//! `|v_ac + (omega c/2, 0)|` (channel `Vrel`). The first row is the steady first pass.

use crate::aero::openfast_ua::{UaInput, UaState, UaVariant, UnsteadyAero, CHANNELS, N_CHANNELS};
use crate::aero::polar::Polar;
use crate::{Error, Result};
use serde::Serialize;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The settings of a driver file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DriverFile {
    /// The driver file.
    pub source: String,
    /// `OutRootName` (the file stem if the file has none).
    pub out_root_name: String,
    /// Speed of sound `SpdSound` (m/s).
    pub speed_of_sound_m_s: f64,
    /// `UAMod` (2 or 3).
    pub ua_mod: u32,
    /// The variant.
    pub variant: UaVariant,
    /// `FLookup`.
    pub flookup: bool,
    /// The airfoil file, resolved against the driver file's folder.
    pub airfoil: PathBuf,
    /// `Chord` (m).
    pub chord_m: f64,
    /// `UseCm`.
    pub use_cm: bool,
    /// `SimMod` (1 reduced-frequency motion, 2 time series).
    pub sim_mod: u32,
    /// `InflowVel` (m/s).
    pub inflow_m_s: f64,
    /// `NCycles`.
    pub n_cycles: f64,
    /// `StepsPerCycle`.
    pub steps_per_cycle: usize,
    /// `Frequency` (Hz).
    pub frequency_hz: f64,
    /// `Amplitude` (deg).
    pub amplitude_deg: f64,
    /// `Mean` (deg).
    pub mean_deg: f64,
    /// `Phase` (steps).
    pub phase_steps: f64,
    /// Time-series file of `SimMod = 2` (resolved), if any.
    pub time_series: Option<PathBuf>,
    /// Distance from the aerodynamic centre to the 3/4-chord point (chords).
    pub d_34: f64,
}

const KEYS: [&str; 28] = [
    "Echo",
    "FldDens",
    "KinVisc",
    "SpdSound",
    "OutRootName",
    "InflowVel",
    "Re",
    "UAMod",
    "FLookup",
    "AirFoil",
    "Chord",
    "Vec_AQ",
    "Vec_AT",
    "UseCm",
    "SimMod",
    "NCycles",
    "StepsPerCycle",
    "Frequency",
    "Amplitude",
    "Mean",
    "Phase",
    "InputsFile",
    "AeroTSFile",
    "TMax_PA",
    "DT_PA",
    "SumPrint",
    "WrAFITables",
    "TMax",
];

fn dvr_err(src: &str, line: usize, msg: impl std::fmt::Display) -> Error {
    Error::invalid("driver", format!("{src}, line {line}: {msg}"))
}

fn strip_quotes(s: &str) -> &str {
    s.trim_matches(|c| c == '"' || c == '\'')
}

impl DriverFile {
    /// Read a driver file (old or current OpenFAST layout; lines are matched by the variable
    /// name that follows the value).
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = crate::input::read_text(path)?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().to_string())
            .unwrap_or_default();
        Self::parse(&text, &path.display().to_string(), &dir, &stem)
    }

    /// Parse driver text; `dir` resolves relative file names, `stem` is the default root name.
    pub fn parse(text: &str, source: &str, dir: &Path, stem: &str) -> Result<Self> {
        let text = crate::input::strip_bom(text);
        let mut vals: std::collections::HashMap<String, (Vec<String>, usize)> = Default::default();
        for (i, raw) in text.lines().enumerate() {
            let line = raw.trim();
            if line.is_empty()
                || line.starts_with('-')
                || line.starts_with('!')
                || line.starts_with('=')
            {
                continue;
            }
            // Tokens, with quoted strings kept whole.
            let mut toks: Vec<String> = Vec::new();
            let mut rest = line;
            while !rest.is_empty() {
                rest = rest.trim_start();
                if rest.is_empty() {
                    break;
                }
                if let Some(r) = rest.strip_prefix('"') {
                    let end = r.find('"').unwrap_or(r.len());
                    toks.push(r[..end].to_string());
                    rest = if end < r.len() { &r[end + 1..] } else { "" };
                } else {
                    let end = rest.find(char::is_whitespace).unwrap_or(rest.len());
                    toks.push(rest[..end].to_string());
                    rest = &rest[end..];
                }
            }
            if let Some(k) = toks
                .iter()
                .position(|t| KEYS.iter().any(|key| key.eq_ignore_ascii_case(t)))
            {
                if k > 0 {
                    vals.entry(toks[k].to_ascii_lowercase())
                        .or_insert((toks[..k].to_vec(), i + 1));
                }
            }
        }
        let get = |k: &str| vals.get(&k.to_ascii_lowercase());
        let num = |k: &str| -> Result<f64> {
            let (v, line) = get(k)
                .ok_or_else(|| Error::invalid("driver", format!("{source}: `{k}` is missing")))?;
            let s = strip_quotes(&v[0]);
            match s.parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(x),
                _ => Err(dvr_err(
                    source,
                    *line,
                    format!("`{k}` = `{s}` is not a finite number"),
                )),
            }
        };
        let flag = |k: &str| -> Result<bool> {
            let (v, line) = get(k)
                .ok_or_else(|| Error::invalid("driver", format!("{source}: `{k}` is missing")))?;
            match strip_quotes(&v[0]).to_ascii_lowercase().as_str() {
                "true" | "t" => Ok(true),
                "false" | "f" => Ok(false),
                o => Err(dvr_err(
                    source,
                    *line,
                    format!("`{k}` must be True or False, got `{o}`"),
                )),
            }
        };
        let text_of = |k: &str| get(k).map(|(v, _)| strip_quotes(&v[0]).to_string());
        let line_of = |k: &str| get(k).map(|v| v.1).unwrap_or(1);
        let ua_mod = num("UAMod")?;
        let variant = UaVariant::from_ua_mod(ua_mod as i64)
            .filter(|_| ua_mod.fract() == 0.0)
            .ok_or_else(|| {
                dvr_err(
                    source,
                    line_of("UAMod"),
                    format!("UAMod must be 2 (Gonzalez) or 3 (Minnema/Pierce) here, got {ua_mod}"),
                )
            })?;
        let flookup = flag("FLookup")?;
        if !flookup {
            return Err(dvr_err(
                source,
                line_of("FLookup"),
                "FLookup must be True (as in OpenFAST's UnsteadyAero)",
            ));
        }
        let airfoil = text_of("AirFoil")
            .ok_or_else(|| Error::invalid("driver", format!("{source}: `AirFoil` is missing")))?;
        let airfoil = dir.join(airfoil);
        let chord = num("Chord")?;
        let sound = num("SpdSound")?;
        for (k, v) in [("Chord", chord), ("SpdSound", sound)] {
            if v <= 0.0 {
                return Err(dvr_err(source, line_of(k), format!("`{k}` must be > 0")));
            }
        }
        let d_34 = match (get("Vec_AQ"), get("Vec_AT")) {
            (Some((q, l)), Some((t, _))) if q.len() >= 2 && t.len() >= 2 => {
                let p = |s: &str| {
                    s.parse::<f64>()
                        .map_err(|_| dvr_err(source, *l, "Vec_AQ/Vec_AT must be numbers"))
                };
                -p(&q[1])? + p(&t[1])?
            }
            _ => 0.5,
        };
        let sim_mod = num("SimMod")?;
        let sim_mod = match sim_mod as i64 {
            1 if sim_mod == 1.0 => 1,
            2 if sim_mod == 2.0 => 2,
            _ => {
                return Err(dvr_err(
                    source,
                    line_of("SimMod"),
                    format!(
                        "SimMod must be 1 (reduced frequency) or 2 (time series), got {sim_mod}"
                    ),
                ))
            }
        };
        let out_root_name = text_of("OutRootName").unwrap_or_else(|| stem.to_string());
        let use_cm = flag("UseCm")?;
        let mut f = Self {
            source: source.to_string(),
            out_root_name,
            speed_of_sound_m_s: sound,
            ua_mod: variant.ua_mod(),
            variant,
            flookup,
            airfoil,
            chord_m: chord,
            use_cm,
            sim_mod,
            inflow_m_s: 0.0,
            n_cycles: 0.0,
            steps_per_cycle: 0,
            frequency_hz: 0.0,
            amplitude_deg: 0.0,
            mean_deg: 0.0,
            phase_steps: 0.0,
            time_series: None,
            d_34,
        };
        if sim_mod == 1 {
            f.inflow_m_s = num("InflowVel")?;
            f.n_cycles = num("NCycles")?;
            let spc = num("StepsPerCycle")?;
            f.frequency_hz = num("Frequency")?;
            f.amplitude_deg = num("Amplitude")?;
            f.mean_deg = num("Mean")?;
            f.phase_steps = num("Phase")?;
            if !(f.inflow_m_s > 0.0 && f.inflow_m_s < 0.7 * sound) {
                return Err(dvr_err(
                    source,
                    line_of("InflowVel"),
                    "InflowVel must be > 0 and below Mach 0.7",
                ));
            }
            if f.n_cycles <= 0.0 {
                return Err(dvr_err(source, line_of("NCycles"), "NCycles must be > 0"));
            }
            if !(spc >= 2.0 && spc.fract() == 0.0) {
                return Err(dvr_err(
                    source,
                    line_of("StepsPerCycle"),
                    "StepsPerCycle must be an integer >= 2",
                ));
            }
            f.steps_per_cycle = spc as usize;
            if f.frequency_hz <= 0.0 {
                return Err(dvr_err(
                    source,
                    line_of("Frequency"),
                    "Frequency must be > 0",
                ));
            }
            if f.mean_deg.abs() + f.amplitude_deg.abs() >= 180.0 {
                return Err(dvr_err(
                    source,
                    line_of("Amplitude"),
                    "|Mean| + |Amplitude| must stay below 180 deg",
                ));
            }
            if f.steps_per_cycle as f64 * f.n_cycles > 1e7 {
                return Err(dvr_err(
                    source,
                    line_of("NCycles"),
                    "more than 1e7 steps requested",
                ));
            }
        } else {
            let ts = text_of("InputsFile")
                .or_else(|| text_of("AeroTSFile"))
                .ok_or_else(|| {
                    Error::invalid(
                        "driver",
                        format!("{source}: SimMod = 2 needs `InputsFile` (or `AeroTSFile`)"),
                    )
                })?;
            f.time_series = Some(dir.join(ts));
        }
        Ok(f)
    }
}

/// The result of a driver run: OpenFAST's channels at OpenFAST's times.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UaDriverRun {
    /// The driver settings.
    pub driver: DriverFile,
    /// Time step (s).
    pub dt_s: f64,
    /// Channel names (without the `AB1N001` node prefix), starting with `Time`.
    pub channels: Vec<String>,
    /// Units, in the same order.
    pub units: Vec<String>,
    /// One row per output time: `Time` then the channel values.
    pub rows: Vec<Vec<f64>>,
}

/// Inputs of one driver step.
fn sim1_input(d: &DriverFile, n: usize, dt: f64) -> UaInput {
    let spc = d.steps_per_cycle as f64;
    let phase = (n as f64 + d.phase_steps - 1.0) * 2.0 * PI / spc;
    let alpha_ref = (d.amplitude_deg * phase.sin() + d.mean_deg).to_radians();
    let omega = (d.amplitude_deg * phase.cos() * 2.0 * PI / spc / dt).to_radians();
    let d_ref2ac = -d.d_34 / 2.0;
    let u = d.inflow_m_s;
    let v_ac = [
        alpha_ref.sin() * u + omega * d_ref2ac * d.chord_m,
        alpha_ref.cos() * u,
    ];
    let v34 = [v_ac[0] + omega * 0.5 * d.chord_m, v_ac[1]];
    UaInput {
        alpha: v_ac[0].atan2(v_ac[1]),
        u: (v34[0] * v34[0] + v34[1] * v34[1]).sqrt(),
        omega,
        v_ac,
    }
}

fn read_time_series(path: &Path) -> Result<Vec<(f64, UaInput)>> {
    let src = path.display().to_string();
    let text = crate::input::read_text(path)?;
    let mut rows = Vec::new();
    for (i, raw) in text.lines().enumerate().skip(8) {
        let t = raw.trim();
        if t.is_empty() {
            continue;
        }
        let v: Vec<f64> = t
            .split_whitespace()
            .map(|s| s.parse::<f64>().unwrap_or(f64::NAN))
            .collect();
        if v.len() < 3 || v.iter().take(4).any(|x| !x.is_finite()) {
            return Err(dvr_err(
                &src,
                i + 1,
                "expected finite columns: time (s), alpha (deg), U (m/s) [, omega (rad/s)]",
            ));
        }
        if v[2] <= 0.0 {
            return Err(dvr_err(&src, i + 1, "U must be > 0"));
        }
        rows.push((v[0], v[1].to_radians(), v[2], v.get(3).copied(), i + 1));
    }
    if rows.len() < 2 {
        return Err(Error::invalid(
            "driver",
            format!("{src}: the time series needs at least 2 rows after the 8 header lines"),
        ));
    }
    let dt = rows[1].0 - rows[0].0;
    let mut out = Vec::with_capacity(rows.len());
    for k in 0..rows.len() {
        if k > 0 && ((rows[k].0 - rows[k - 1].0) - dt).abs() > 1e-6 * dt.abs().max(1e-12)
            || dt <= 0.0
        {
            return Err(dvr_err(
                &src,
                rows[k].4,
                "times must be equally spaced and increasing",
            ));
        }
        let omega = rows[k].3.unwrap_or_else(|| {
            let (a, b) = (k.saturating_sub(1), (k + 1).min(rows.len() - 1));
            (rows[b].1 - rows[a].1) / (rows[b].0 - rows[a].0)
        });
        out.push((rows[k].0, UaInput::new(rows[k].1, rows[k].2, omega)));
    }
    Ok(out)
}

/// Run a driver file.
pub fn run(d: &DriverFile) -> Result<UaDriverRun> {
    let polar = Arc::new(Polar::from_file(&d.airfoil)?);
    let view = polar.view(None);
    let model = UnsteadyAero::new(view, d.variant, d.chord_m, d.speed_of_sound_m_s, d.use_cm)?;
    let inputs: Vec<(f64, UaInput)> = if d.sim_mod == 1 {
        let sim_time = d.n_cycles / d.frequency_hz;
        let n = (d.steps_per_cycle as f64 * d.n_cycles).floor() as usize;
        if n == 0 {
            return Err(Error::invalid(
                "driver",
                format!("{}: no steps (NCycles x StepsPerCycle < 1)", d.source),
            ));
        }
        let dt = sim_time / n as f64;
        (1..=n)
            .map(|k| ((k - 1) as f64 * dt, sim1_input(d, k, dt)))
            .collect()
    } else {
        let p = d.time_series.clone().unwrap_or_default();
        read_time_series(&p)?
    };
    let dt = if inputs.len() > 1 {
        inputs[1].0 - inputs[0].0
    } else {
        1.0
    };
    for (t, u) in &inputs {
        if u.u >= d.speed_of_sound_m_s {
            return Err(Error::invalid(
                "driver",
                format!("{}: Mach number >= 1 at t = {t} s", d.source),
            ));
        }
    }
    let mut state = UaState::default();
    let mut rows = Vec::with_capacity(inputs.len());
    for (t, u) in &inputs {
        let y = model.step(&mut state, u, dt);
        let mut r = Vec::with_capacity(N_CHANNELS + 1);
        r.push(*t);
        r.extend_from_slice(&y.values);
        if r.iter().any(|v| !v.is_finite()) {
            return Err(Error::numerical(
                "UnsteadyAero driver",
                format!("non-finite output at t = {t} s"),
            ));
        }
        rows.push(r);
    }
    let mut channels = vec!["Time".to_string()];
    let mut units = vec!["(s)".to_string()];
    for (n, u) in CHANNELS {
        channels.push(n.to_string());
        units.push(u.to_string());
    }
    Ok(UaDriverRun {
        driver: d.clone(),
        dt_s: dt,
        channels,
        units,
        rows,
    })
}

/// The one-blank delimiter and Fortran `ES19.5E3`: `-1.30518E-001` right-justified in 20.
fn es19(v: f64) -> String {
    let s = format!("{v:.5e}");
    let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
    let e: i32 = e.parse().unwrap_or(0);
    let sign = if e < 0 { '-' } else { '+' };
    format!("{:>20}", format!("{m}E{sign}{:03}", e.abs()))
}

impl UaDriverRun {
    /// The run in OpenFAST's text format: 6 preamble lines, channel names, units, one row per
    /// time (`F19.6` time, then a blank and `ES19.5E3` per value). `node_prefix` writes the channel names of the
    /// current OpenFAST driver (`AB1N001Alpha`, ...); without it, those of `UA2.out`
    /// (no prefix, no quasi-steady channels).
    pub fn to_out_text(&self, node_prefix: bool) -> String {
        let ncol = if node_prefix || self.channels.len() < N_CHANNELS + 1 {
            self.channels.len()
        } else {
            self.channels.len() - 6
        };
        let mut s = String::new();
        s.push('\n');
        s.push_str("These predictions were generated by stallflutter ua-driver (UnsteadyAero BL variants).\n");
        s.push_str("\n\n \n\n");
        for (i, c) in self.channels.iter().take(ncol).enumerate() {
            let name = if node_prefix && i > 0 {
                format!("AB1N001{c}")
            } else {
                c.clone()
            };
            // Time in A19; every other column is the one-blank delimiter and A19.
            s.push_str(&format!("{:>w$}", name, w = if i == 0 { 19 } else { 20 }));
        }
        s.push('\n');
        for (i, u) in self.units.iter().take(ncol).enumerate() {
            s.push_str(&format!("{:>w$}", u, w = if i == 0 { 19 } else { 20 }));
        }
        s.push('\n');
        for r in &self.rows {
            s.push_str(&format!("{:>19.6}", r[0]));
            for v in r.iter().take(ncol).skip(1) {
                s.push_str(&es19(*v));
            }
            s.push('\n');
        }
        s
    }

    /// Values of a channel over the rows.
    pub fn channel(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.channels.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[i]).collect())
    }
}

/// An OpenFAST text output file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OutFile {
    /// Channel names as written.
    pub channels: Vec<String>,
    /// Units.
    pub units: Vec<String>,
    /// Rows of values.
    pub rows: Vec<Vec<f64>>,
}

/// A channel name without an `AB<b>N<nnn>` node prefix.
pub fn strip_node_prefix(name: &str) -> &str {
    let b = name.as_bytes();
    if b.len() > 7 && name.starts_with("AB") && b[2].is_ascii_digit() {
        if let Some(np) = name[3..].find('N') {
            let rest = &name[3 + np + 1..];
            if rest.len() > 3 && rest.as_bytes()[..3].iter().all(u8::is_ascii_digit) {
                return &rest[3..];
            }
        }
    }
    name
}

impl OutFile {
    /// Parse OpenFAST's text output: the first line whose first word is `Time` holds the
    /// names, the next the units, then one row per line.
    pub fn parse(text: &str, source: &str) -> Result<Self> {
        let lines: Vec<&str> = text.lines().collect();
        let h = lines
            .iter()
            .position(|l| l.split_whitespace().next() == Some("Time"))
            .ok_or_else(|| {
                Error::invalid(
                    "baseline",
                    format!("{source}: no header line starting with `Time`"),
                )
            })?;
        let channels: Vec<String> = lines[h].split_whitespace().map(str::to_string).collect();
        let units: Vec<String> = lines
            .get(h + 1)
            .map(|l| l.split_whitespace().map(str::to_string).collect())
            .unwrap_or_default();
        let mut rows = Vec::new();
        for (i, l) in lines.iter().enumerate().skip(h + 2) {
            if l.trim().is_empty() {
                continue;
            }
            let v: Vec<f64> = l
                .split_whitespace()
                .map(|s| s.replace('D', "E").parse::<f64>().unwrap_or(f64::NAN))
                .collect();
            if v.len() != channels.len() || v.iter().any(|x| !x.is_finite()) {
                return Err(Error::invalid(
                    "baseline",
                    format!(
                        "{source}, line {}: expected {} numbers",
                        i + 1,
                        channels.len()
                    ),
                ));
            }
            rows.push(v);
        }
        Ok(Self {
            channels,
            units,
            rows,
        })
    }

    /// A channel's values by name (node prefix ignored).
    pub fn channel(&self, name: &str) -> Option<Vec<f64>> {
        let i = self
            .channels
            .iter()
            .position(|c| strip_node_prefix(c) == name)?;
        Some(self.rows.iter().map(|r| r[i]).collect())
    }
}

/// Difference of one channel between a run and a baseline.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ChannelDifference {
    /// Channel name.
    pub channel: String,
    /// Largest absolute difference over the rows.
    pub max_abs: f64,
    /// Time of the largest difference (s).
    pub at_time_s: f64,
}

/// `stallflutter ua-driver --json`: the run, the output file it was written to, and its
/// comparison with a reference output (OpenFAST's), if one was given.
#[derive(Debug, Clone, Serialize)]
pub struct UaDriverRecord<'a> {
    /// The run.
    pub run: &'a UaDriverRun,
    /// Path of the written output file.
    pub file: String,
    /// Per-channel differences against the reference output.
    pub comparison: Option<Vec<ChannelDifference>>,
}

/// Compare a run with a baseline channel by channel (rows at equal times; names matched without
/// the node prefix). Errors if the times differ.
pub fn compare(run: &UaDriverRun, base: &OutFile) -> Result<Vec<ChannelDifference>> {
    let tb = base
        .channel("Time")
        .ok_or_else(|| Error::invalid("baseline", "no Time channel"))?;
    if tb.len() != run.rows.len() {
        return Err(Error::invalid(
            "baseline",
            format!(
                "{} rows in the baseline, {} in the run",
                tb.len(),
                run.rows.len()
            ),
        ));
    }
    for (k, (a, r)) in tb.iter().zip(&run.rows).enumerate() {
        if (a - r[0]).abs() > 2e-6 {
            return Err(Error::invalid(
                "baseline",
                format!(
                    "row {}: time {a} s in the baseline, {} s in the run",
                    k + 1,
                    r[0]
                ),
            ));
        }
    }
    let mut out = Vec::new();
    for (i, c) in run.channels.iter().enumerate().skip(1) {
        if let Some(b) = base.channel(c) {
            let mut best = (0.0, 0.0);
            for (k, r) in run.rows.iter().enumerate() {
                let d = (r[i] - b[k]).abs();
                if d > best.0 {
                    best = (d, r[0]);
                }
            }
            out.push(ChannelDifference {
                channel: c.clone(),
                max_abs: best.0,
                at_time_s: best.1,
            });
        }
    }
    Ok(out)
}

/// Inputs of `SimMod = 1` at any time `t` (s): the driver's formulas with the phase continuous
/// in time (`n = 1 + t/dt`).
fn sim1_input_at(d: &DriverFile, t: f64, dt: f64) -> UaInput {
    let n = 1.0 + t / dt;
    let spc = d.steps_per_cycle as f64;
    let phase = (n + d.phase_steps - 1.0) * 2.0 * PI / spc;
    let alpha_ref = (d.amplitude_deg * phase.sin() + d.mean_deg).to_radians();
    let omega = (d.amplitude_deg * phase.cos() * 2.0 * PI / spc / dt).to_radians();
    let u = d.inflow_m_s;
    let v_ac = [
        alpha_ref.sin() * u - omega * d.d_34 / 2.0 * d.chord_m,
        alpha_ref.cos() * u,
    ];
    let v34 = [v_ac[0] + omega * 0.5 * d.chord_m, v_ac[1]];
    UaInput {
        alpha: v_ac[0].atan2(v_ac[1]),
        u: (v34[0] * v34[0] + v34[1] * v34[1]).sqrt(),
        omega,
        v_ac,
    }
}

/// Run the motion of a `SimMod = 1` driver file with a continuous-time aerodynamic model of
/// this library (e.g. the 12-state `bl` on the same polar), for comparison with the
/// UnsteadyAero variants: classical RK4 with `substeps` steps per driver step, the model's
/// discrete mode updated after each; inputs `alpha` (at the aerodynamic centre),
/// `q = omega c / U` and `alpha'` (central difference) from the driver's kinematics; the model
/// prepared for `InflowVel`. Channels `Time, Alpha, Vrel, Cn, Cc, Cl, Cd, Cm` (`Cd` with the
/// polar's `Cd0` added, as UnsteadyAero does; `Cn`, `Cc` recomposed from `Cl`, `Cd`).
pub fn run_aero_model<A: crate::aero::AeroModel>(
    aero: &A,
    d: &DriverFile,
    cd0: f64,
    substeps: usize,
) -> Result<UaDriverRun> {
    use crate::aero::{AeroInput, Branch, MAX_AERO_STATES};
    if d.sim_mod != 1 {
        return Err(Error::invalid(
            "driver",
            "the comparison with a continuous model needs SimMod = 1",
        ));
    }
    if !(1..=10_000).contains(&substeps) {
        return Err(Error::invalid("substeps", "must be in [1, 10000]"));
    }
    let n = (d.steps_per_cycle as f64 * d.n_cycles).floor() as usize;
    let dt = d.n_cycles / d.frequency_hz / n.max(1) as f64;
    let inp = |t: f64| -> AeroInput {
        let u = sim1_input_at(d, t, dt);
        let e = 1e-6 * dt;
        let ad =
            (sim1_input_at(d, t + e, dt).alpha - sim1_input_at(d, t - e, dt).alpha) / (2.0 * e);
        AeroInput {
            alpha: u.alpha,
            q: u.omega * d.chord_m / aero.speed(),
            alpha_dot: ad,
        }
    };
    let ns = aero.n_states();
    let mut x = [0.0; MAX_AERO_STATES];
    let mut mode = aero.steady(inp(0.0).alpha, &mut x);
    aero.update_mode(&x, &inp(0.0), &mut mode, 0.0);
    let h = dt / substeps as f64;
    // Settle at the first row's motion (angle and pitch rate held, 200 chord passages), so the
    // pitch-rate lags start in equilibrium as UnsteadyAero's first pass assumes.
    let hold = {
        let i0 = inp(0.0);
        AeroInput {
            alpha_dot: 0.0,
            ..i0
        }
    };
    let n_hold = ((400.0 * d.chord_m / d.inflow_m_s) / h).ceil().min(2e6) as usize;
    for _ in 0..n_hold {
        let f = |x: &[f64; MAX_AERO_STATES], mode: &A::Mode| {
            let mut dx = [0.0; MAX_AERO_STATES];
            aero.derivatives(x, &hold, mode, Branch::AsWritten, &mut dx);
            dx
        };
        let k1 = f(&x, &mode);
        let mut y = x;
        (0..ns).for_each(|i| y[i] = x[i] + 0.5 * h * k1[i]);
        let k2 = f(&y, &mode);
        (0..ns).for_each(|i| y[i] = x[i] + 0.5 * h * k2[i]);
        let k3 = f(&y, &mode);
        (0..ns).for_each(|i| y[i] = x[i] + h * k3[i]);
        let k4 = f(&y, &mode);
        (0..ns).for_each(|i| x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
    }
    let rhs = |x: &[f64; MAX_AERO_STATES], t: f64, mode: &A::Mode| -> [f64; MAX_AERO_STATES] {
        let mut dx = [0.0; MAX_AERO_STATES];
        aero.derivatives(x, &inp(t), mode, Branch::AsWritten, &mut dx);
        dx
    };
    let mut rows = Vec::with_capacity(n);
    let mut t = 0.0;
    for k in 0..n {
        let tk = k as f64 * dt;
        if k > 0 {
            for _ in 0..substeps {
                let k1 = rhs(&x, t, &mode);
                let mut y = x;
                (0..ns).for_each(|i| y[i] = x[i] + 0.5 * h * k1[i]);
                let k2 = rhs(&y, t + 0.5 * h, &mode);
                (0..ns).for_each(|i| y[i] = x[i] + 0.5 * h * k2[i]);
                let k3 = rhs(&y, t + 0.5 * h, &mode);
                (0..ns).for_each(|i| y[i] = x[i] + h * k3[i]);
                let k4 = rhs(&y, t + h, &mode);
                (0..ns).for_each(|i| x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
                t += h;
                aero.update_mode(&x, &inp(t), &mut mode, h);
            }
            t = tk;
        }
        let i = inp(tk);
        let u = sim1_input_at(d, tk, dt);
        let l = aero.loads(&x, i.alpha, i.q, &mode, Branch::AsWritten);
        let (sa, ca) = i.alpha.sin_cos();
        let cl = l.cl;
        let cd = l.cn * sa - l.ct * ca + cd0;
        let row = vec![
            tk,
            i.alpha.to_degrees(),
            u.u,
            cl * ca + cd * sa,
            cl * sa - cd * ca,
            cl,
            cd,
            l.cm,
        ];
        if row.iter().any(|v| !v.is_finite()) {
            return Err(Error::numerical(
                "UnsteadyAero driver",
                format!("non-finite loads at t = {tk} s"),
            ));
        }
        rows.push(row);
    }
    let names = ["Time", "Alpha", "Vrel", "Cn", "Cc", "Cl", "Cd", "Cm"];
    let units = ["(s)", "(deg)", "(m/s)", "(-)", "(-)", "(-)", "(-)", "(-)"];
    Ok(UaDriverRun {
        driver: d.clone(),
        dt_s: dt,
        channels: names.iter().map(|s| s.to_string()).collect(),
        units: units.iter().map(|s| s.to_string()).collect(),
        rows,
    })
}

/// The 12-state `bl` model of this library on the driver's polar (`parameters = "polar"`,
/// separation `separation`), run on the driver's motion with [`run_aero_model`]: the
/// comparison of the paper's model with UnsteadyAero on the same airfoil.
pub fn run_classic(d: &DriverFile, separation: crate::case::Separation) -> Result<UaDriverRun> {
    let mut case = crate::Case::dos_santos_2017();
    case.structure.chord_m = d.chord_m;
    case.structure.elastic_axis = 0.25;
    case.flow.speed_of_sound_m_s = d.speed_of_sound_m_s;
    case.aero.model = crate::AeroKind::Bl;
    case.aero.polar = Some(crate::case::PolarCase {
        file: d.airfoil.display().to_string(),
        separation,
        parameters: crate::case::ParameterSource::Polar,
        reynolds_millions: None,
        alpha0_deg: None,
        use_cm: d.use_cm,
        data: None,
        prepared: None,
    });
    case.validate()?;
    let model = crate::Model::new(&case)?;
    let cd0 = model
        .prepared_airfoil()
        .map(|a| a.view.ua.cd0)
        .unwrap_or(0.0);
    let aero = model.aero(d.inflow_m_s)?;
    run_aero_model(&aero, d, cd0, 50)
}
