//! `Case.sweep` / `Case.sweep_arrays`: bifurcation diagrams (the CLI's `sweep` subcommand).
//!
//! Thin by design, like the rest of the binding: the arguments are checked and resolved here
//! (the same checks as the CLI's `sweep`, worded as `ArgumentError`s), the library's
//! [`stallflutter::sweep::sweep`] runs with the GIL released (it spreads the runs over rayon
//! threads), and its [`SweepPoint`]s are handed back either as the CLI's `--json` object or as
//! numpy columns.

use crate::convert::{aero_kind, model, preset, to_py};
use crate::errors::{argument, run_err};
use numpy::PyArray1;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList, PyString};
use serde::Serialize;
use stallflutter::sweep::{BranchKind, SweepOptions, SweepPoint};
use stallflutter::{AeroKind, Case};

/// Names of the columns of `Case.sweep_arrays`, in order: the columns of the CLI's
/// `bifurcation.csv` (`sweep --out`; the first nine are the keys of a point of
/// `stallflutter sweep --json`), then the peak-to-peak amplitudes of the library's
/// `SweepPoint::pitch_pp_deg` / `plunge_pp_mm`.
pub(crate) const SWEEP_FIELDS: [&str; 16] = {
    let b = stallflutter::sweep::BIFURCATION_COLUMNS;
    [
        b[0],
        b[1],
        b[2],
        b[3],
        b[4],
        b[5],
        b[6],
        b[7],
        b[8],
        b[9],
        b[10],
        b[11],
        b[12],
        b[13],
        "pitch_pp_deg",
        "plunge_pp_mm",
    ]
};

/// One point as the CLI's `sweep --json` prints it (the same fields, built the same way).
#[derive(Serialize)]
struct PointRecord {
    preset_deg: f64,
    speed_m_s: f64,
    branch: &'static str,
    pitch_max_deg: f64,
    pitch_min_deg: f64,
    plunge_max_mm: f64,
    plunge_min_mm: f64,
    frequency_hz: Option<f64>,
    response: &'static str,
}

impl From<&SweepPoint> for PointRecord {
    fn from(p: &SweepPoint) -> Self {
        Self {
            preset_deg: p.preset_deg,
            speed_m_s: p.speed_m_s,
            branch: p.branch.as_str(),
            pitch_max_deg: p.pitch_max_deg,
            pitch_min_deg: p.pitch_min_deg,
            plunge_max_mm: p.plunge_max_mm,
            plunge_min_mm: p.plunge_min_mm,
            frequency_hz: p.frequency_hz,
            response: p.response.as_str(),
        }
    }
}

/// The object printed by `stallflutter sweep --json`.
#[derive(Serialize)]
struct SweepRecord {
    aero: &'static str,
    points: Vec<PointRecord>,
}

/// `name`'s numbers: a number or an iterable of numbers (lists, tuples, numpy arrays, ...).
/// Strings are refused (they are iterable, but never meant as numbers).
fn numbers(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<f64>> {
    let type_name = |o: &Bound<'_, PyAny>| -> String {
        o.get_type()
            .name()
            .map(|n| n.to_string())
            .unwrap_or_else(|_| "?".into())
    };
    if obj.is_instance_of::<PyString>() || obj.is_instance_of::<PyBytes>() {
        return Err(PyTypeError::new_err(format!(
            "{name} must be a number or an iterable of numbers, got {}",
            type_name(obj)
        )));
    }
    let iter = match obj.try_iter() {
        Ok(it) => it,
        Err(_) => {
            return obj.extract::<f64>().map(|v| vec![v]).map_err(|_| {
                PyTypeError::new_err(format!(
                    "{name} must be a number or an iterable of numbers, got {}",
                    type_name(obj)
                ))
            })
        }
    };
    let mut out = Vec::new();
    for (i, item) in iter.enumerate() {
        let item = item?;
        let v = item.extract::<f64>().map_err(|_| {
            PyTypeError::new_err(format!(
                "{name}[{i}] must be a number, got {}",
                type_name(&item)
            ))
        })?;
        out.push(v);
    }
    Ok(out)
}

/// The branches: `None` = all three; a string is comma-separated like the CLI's `--branches`
/// (`"up,down"`), anything else an iterable of branch names.
fn branches(py: Python<'_>, obj: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<BranchKind>> {
    let names: Vec<String> = match obj {
        None => return Ok(vec![BranchKind::Up, BranchKind::Down, BranchKind::Fresh]),
        Some(o) if o.is_instance_of::<PyString>() => o
            .extract::<String>()?
            .split(',')
            .map(|s| s.trim().to_string())
            .collect(),
        Some(o) => {
            let iter = o.try_iter().map_err(|_| {
                PyTypeError::new_err(format!(
                    "branches must be a string or an iterable of strings, got {}",
                    o.get_type()
                        .name()
                        .map(|n| n.to_string())
                        .unwrap_or_default()
                ))
            })?;
            let mut v = Vec::new();
            for (i, item) in iter.enumerate() {
                let item = item?;
                let s =
                    item.extract::<String>().map_err(|_| {
                        PyTypeError::new_err(format!(
                        "branches[{i}] must be a string (\"up\", \"down\" or \"fresh\"), got {}",
                        item.get_type().name().map(|n| n.to_string()).unwrap_or_default()
                    ))
                    })?;
                v.push(s);
            }
            v
        }
    };
    if names.is_empty() {
        return Err(argument(
            py,
            "branches",
            "give at least one branch (up, down or fresh)".into(),
        ));
    }
    names
        .iter()
        .map(|s| match s.as_str() {
            "up" => Ok(BranchKind::Up),
            "down" => Ok(BranchKind::Down),
            "fresh" => Ok(BranchKind::Fresh),
            o => Err(argument(
                py,
                "branches",
                format!("unknown branch `{o}` (expected up, down or fresh)"),
            )),
        })
        .collect()
}

/// Resolve the arguments as the CLI's `sweep` does and run the library's sweep with the GIL
/// released. Returns the aerodynamic model used and the points in the library's order
/// (preset as given, branch up/down/fresh, airspeed ascending).
pub(crate) fn run(
    py: Python<'_>,
    case: &Case,
    speeds: &Bound<'_, PyAny>,
    presets: Option<&Bound<'_, PyAny>>,
    aero: Option<&str>,
    branches_arg: Option<&Bound<'_, PyAny>>,
    duration_s: Option<f64>,
) -> PyResult<(AeroKind, Vec<SweepPoint>)> {
    let kind = aero_kind(py, case, aero)?;
    let m = model(py, case, aero)?;

    let speeds = numbers(speeds, "speeds")?;
    if speeds.is_empty() {
        return Err(argument(py, "speeds", "give at least one airspeed".into()));
    }
    if let Some((i, u)) = speeds
        .iter()
        .enumerate()
        .find(|(_, u)| !(u.is_finite() && **u > 0.0))
    {
        return Err(argument(
            py,
            "speeds",
            format!("airspeeds must be finite and > 0 m/s, got speeds[{i}] = {u}"),
        ));
    }

    let presets = match presets {
        None => vec![preset(case, None)],
        Some(p) => numbers(p, "presets")?,
    };
    if presets.is_empty() {
        return Err(argument(
            py,
            "presets",
            "give at least one preset (or None for the case's preset)".into(),
        ));
    }

    let branches = branches(py, branches_arg)?;

    let mut sim = m.sim_options();
    if let Some(d) = duration_s {
        if !(d.is_finite() && d > sim.dt) {
            return Err(argument(
                py,
                "duration",
                format!("duration_s must be > dt ({} s), got {d}", sim.dt),
            ));
        }
        if d / sim.dt > 1e8 {
            return Err(argument(
                py,
                "duration",
                format!(
                    "duration_s = {d} s is more than 1e8 steps of dt = {} s",
                    sim.dt
                ),
            ));
        }
        sim.duration = d;
    }

    // The library's range checks (preset within (-90, 90) deg, airspeed below Mach 0.7)
    // before any run starts, as the CLI does.
    let fastest = speeds.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    for &p in &presets {
        m.system(fastest, p).map_err(|e| run_err(py, e))?;
    }

    let opt = SweepOptions {
        speeds,
        presets,
        branches,
        sim,
    };
    let points = py
        .detach(|| stallflutter::sweep::sweep(&m, &opt, &|| {}))
        .map_err(|e| run_err(py, e))?;
    Ok((kind, points))
}

/// The points as the CLI's `sweep --json` object: `{"aero": ..., "points": [...]}`.
pub(crate) fn record<'py>(
    py: Python<'py>,
    kind: AeroKind,
    points: &[SweepPoint],
) -> PyResult<Bound<'py, PyAny>> {
    to_py(
        py,
        &SweepRecord {
            aero: kind.as_str(),
            points: points.iter().map(PointRecord::from).collect(),
        },
    )
}

/// The points as columns: `{name: 1-D numpy array}` in the order of [`SWEEP_FIELDS`];
/// `float64` columns (`NaN` where the library has no value) and `str` columns for `branch`
/// and `response`.
pub(crate) fn arrays<'py>(py: Python<'py>, points: &[SweepPoint]) -> PyResult<Bound<'py, PyDict>> {
    let np_array = py.import("numpy")?.getattr("array")?;
    let d = PyDict::new(py);
    for name in SWEEP_FIELDS {
        let col = |f: fn(&SweepPoint) -> f64| -> Bound<'py, PyAny> {
            PyArray1::from_vec(py, points.iter().map(f).collect()).into_any()
        };
        let strings = |f: fn(&SweepPoint) -> &'static str| -> PyResult<Bound<'py, PyAny>> {
            let list = PyList::new(py, points.iter().map(f))?;
            np_array.call1((list, "str"))
        };
        let value = match name {
            "preset_deg" => col(|p| p.preset_deg),
            "speed_m_s" => col(|p| p.speed_m_s),
            "branch" => strings(|p| p.branch.as_str())?,
            "pitch_max_deg" => col(|p| p.pitch_max_deg),
            "pitch_min_deg" => col(|p| p.pitch_min_deg),
            "plunge_max_mm" => col(|p| p.plunge_max_mm),
            "plunge_min_mm" => col(|p| p.plunge_min_mm),
            "frequency_hz" => col(|p| p.frequency_hz.unwrap_or(f64::NAN)),
            "response" => strings(|p| p.response.as_str())?,
            "pitch_pp_deg" => col(SweepPoint::pitch_pp_deg),
            "plunge_pp_mm" => col(SweepPoint::plunge_pp_mm),
            "pitch_mean_deg" => col(|p| p.pitch_mean_deg),
            "plunge_mean_mm" => col(|p| p.plunge_mean_mm),
            "incidence_max_deg" => col(|p| p.incidence_max_deg),
            "vortex_incidence_deg" => col(|p| p.vortex_incidence_deg.unwrap_or(f64::NAN)),
            "reattachment_incidence_deg" => {
                col(|p| p.reattachment_incidence_deg.unwrap_or(f64::NAN))
            }
            other => unreachable!("column {other} not handled"),
        };
        d.set_item(name, value)?;
    }
    Ok(d)
}
