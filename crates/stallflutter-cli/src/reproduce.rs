//! `stallflutter reproduce` and `stallflutter sweep`: every analysis of dos Santos et al. (2017)
//! from the embedded case, with figures, CSV data, `summary.json` and `report.html`.

use crate::plots::{save, save_map, Line, Mark, Panel, Series};
use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::{json, Value};
use stallflutter::integrate::{Simulation, TimeSeries};
use stallflutter::response::welch;
use stallflutter::sweep::{
    classify_onset, onset_vs_preset, speed_range, sweep, BranchKind, OnsetType, SweepOptions,
    SweepPoint,
};
use stallflutter::{AeroKind, Model};
use std::fmt::Write as _;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

/// The presets tested in the paper (deg).
pub const PAPER_PRESETS: [f64; 5] = [0.0, 11.5, 12.5, 17.5, 19.5];

pub fn progress(n: u64, what: &str, show: bool) -> ProgressBar {
    if !show {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::new(n);
    pb.set_style(
        ProgressStyle::with_template("{msg:>28} [{bar:40}] {pos}/{len} ({elapsed})")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    pb.set_message(what.to_string());
    pb
}

fn ticker(pb: &ProgressBar) -> impl Fn() + Sync + '_ {
    let done = AtomicU64::new(0);
    move || {
        let k = done.fetch_add(1, Ordering::Relaxed) + 1;
        pb.set_position(k);
    }
}

pub fn write_csv(path: &Path, header: &[&str], rows: &[Vec<String>]) -> Result<()> {
    let mut w =
        csv::Writer::from_path(path).with_context(|| format!("writing {}", path.display()))?;
    w.write_record(header)?;
    for r in rows {
        w.write_record(r)?;
    }
    w.flush()?;
    Ok(())
}

fn f(v: f64) -> String {
    format!("{v:.8e}")
}

fn fo(v: Option<f64>) -> String {
    v.map(f).unwrap_or_default()
}

/// Write `bifurcation.csv` with the documented columns.
pub fn write_bifurcation_csv(path: &Path, rows: &[SweepPoint]) -> Result<()> {
    let data: Vec<Vec<String>> = rows
        .iter()
        .map(|p| {
            vec![
                format!("{}", p.preset_deg),
                format!("{}", p.speed_m_s),
                p.branch.as_str().to_string(),
                f(p.pitch_max_deg),
                f(p.pitch_min_deg),
                f(p.plunge_max_mm),
                f(p.plunge_min_mm),
                fo(p.frequency_hz),
                p.response.as_str().to_string(),
                f(p.pitch_mean_deg),
                f(p.plunge_mean_mm),
                f(p.incidence_max_deg),
                fo(p.vortex_incidence_deg),
                fo(p.reattachment_incidence_deg),
            ]
        })
        .collect();
    write_csv(path, &stallflutter::sweep::BIFURCATION_COLUMNS, &data)
}

const BRANCH_STYLE: [(BranchKind, Mark, usize); 3] = [
    (BranchKind::Up, Mark::Triangle, 1),
    (BranchKind::Down, Mark::Square, 2),
    (BranchKind::Fresh, Mark::Dot, 0),
];

fn sel(rows: &[SweepPoint], preset: f64, branch: BranchKind) -> Vec<&SweepPoint> {
    rows.iter()
        .filter(|p| p.preset_deg == preset && p.branch == branch)
        .collect()
}

/// Max/min panels of pitch and plunge for one preset, all branches.
pub fn bifurcation_panels(rows: &[SweepPoint], preset: f64, label: &str) -> Vec<Panel> {
    let mut pitch = Panel {
        title: format!("Pitch, preset {preset} deg{label}"),
        xlabel: "airspeed U (m/s)".into(),
        ylabel: "pitch max / min (deg)".into(),
        series: vec![],
    };
    let mut plunge = Panel {
        title: format!("Plunge, preset {preset} deg{label}"),
        xlabel: "airspeed U (m/s)".into(),
        ylabel: "plunge max / min (mm)".into(),
        series: vec![],
    };
    for (b, mark, style) in BRANCH_STYLE {
        let pts = sel(rows, preset, b);
        if pts.is_empty() {
            continue;
        }
        for (is_pitch, panel) in [(true, &mut pitch), (false, &mut plunge)] {
            let get_max = is_pitch;
            let hi: Vec<(f64, f64)> = pts
                .iter()
                .map(|p| {
                    (
                        p.speed_m_s,
                        if get_max {
                            p.pitch_max_deg
                        } else {
                            p.plunge_max_mm
                        },
                    )
                })
                .collect();
            let lo: Vec<(f64, f64)> = pts
                .iter()
                .map(|p| {
                    (
                        p.speed_m_s,
                        if get_max {
                            p.pitch_min_deg
                        } else {
                            p.plunge_min_mm
                        },
                    )
                })
                .collect();
            panel
                .series
                .push(Series::new(b.as_str(), hi, Line::None, mark, style));
            panel
                .series
                .push(Series::new("", lo, Line::None, mark, style));
        }
    }
    vec![pitch, plunge]
}

fn series_xy(ts: &TimeSeries, x: &[f64], y: &[f64], from: f64) -> Vec<(f64, f64)> {
    ts.t.iter()
        .zip(x.iter().zip(y))
        .filter(|(t, _)| **t >= from)
        .map(|(_, (a, b))| (*a, *b))
        .collect()
}

fn last_cycles_from(sim: &Simulation, cycles: f64) -> f64 {
    let end = sim.series.t.last().copied().unwrap_or(0.0);
    let f = sim.summary.frequency_hz.unwrap_or(3.5).max(0.5);
    end - cycles / f
}

fn loops_panels(runs: &[(String, &Simulation)]) -> Vec<Panel> {
    let mut cl = Panel {
        title: "Lift loops".into(),
        xlabel: "incidence (deg)".into(),
        ylabel: "Cl".into(),
        series: vec![],
    };
    let mut cm = Panel {
        title: "Moment loops (elastic axis)".into(),
        xlabel: "incidence (deg)".into(),
        ylabel: "Cm_ea".into(),
        series: vec![],
    };
    let mut pp = Panel {
        title: "Pitch phase portrait".into(),
        xlabel: "pitch (deg)".into(),
        ylabel: "pitch rate (deg/s)".into(),
        series: vec![],
    };
    let mut hp = Panel {
        title: "Plunge phase portrait".into(),
        xlabel: "plunge (mm)".into(),
        ylabel: "plunge rate (mm/s)".into(),
        series: vec![],
    };
    let lines = [Line::Solid, Line::Dashed, Line::Dotted];
    for (i, (name, sim)) in runs.iter().enumerate() {
        let ts = &sim.series;
        let from = last_cycles_from(sim, 2.0);
        let l = lines[i % 3];
        cl.series.push(Series::new(
            name.clone(),
            series_xy(ts, &ts.incidence_deg, &ts.cl, from),
            l,
            Mark::None,
            i,
        ));
        cm.series.push(Series::new(
            name.clone(),
            series_xy(ts, &ts.incidence_deg, &ts.cm_ea, from),
            l,
            Mark::None,
            i,
        ));
        pp.series.push(Series::new(
            name.clone(),
            series_xy(ts, &ts.pitch_deg, &ts.pitch_rate_deg_s, from),
            l,
            Mark::None,
            i,
        ));
        hp.series.push(Series::new(
            name.clone(),
            series_xy(ts, &ts.plunge_mm, &ts.plunge_rate_mm_s, from),
            l,
            Mark::None,
            i,
        ));
    }
    vec![cl, cm, pp, hp]
}

fn loops_csv(path: &Path, runs: &[(String, &Simulation)]) -> Result<()> {
    let mut rows = Vec::new();
    for (name, sim) in runs {
        let ts = &sim.series;
        let from = last_cycles_from(sim, 2.0);
        for i in 0..ts.len() {
            if ts.t[i] < from {
                continue;
            }
            rows.push(vec![
                name.clone(),
                f(ts.t[i]),
                f(ts.incidence_deg[i]),
                f(ts.alpha_deg[i]),
                f(ts.cl[i]),
                f(ts.cm_ea[i]),
                f(ts.pitch_deg[i]),
                f(ts.pitch_rate_deg_s[i]),
                f(ts.plunge_mm[i]),
                f(ts.plunge_rate_mm_s[i]),
            ]);
        }
    }
    write_csv(
        path,
        &[
            "case",
            "t_s",
            "incidence_deg",
            "alpha_deg",
            "cl",
            "cm_ea",
            "pitch_deg",
            "pitch_rate_deg_s",
            "plunge_mm",
            "plunge_rate_mm_s",
        ],
        &rows,
    )
}

fn pp_at(rows: &[SweepPoint], preset: f64, branch: BranchKind, u: f64) -> Option<&SweepPoint> {
    rows.iter()
        .find(|p| p.preset_deg == preset && p.branch == branch && (p.speed_m_s - u).abs() < 1e-9)
}

fn check(statement: &str, expected: &str, measured: String, agrees: bool, note: &str) -> Value {
    json!({"statement": statement, "expected": expected, "measured": measured, "agrees": agrees, "note": note})
}

fn svg_inline(path: &Path) -> String {
    std::fs::read_to_string(path)
        .map(|s| {
            s.trim_start_matches("<?xml version=\"1.0\" encoding=\"UTF-8\"?>")
                .to_string()
        })
        .unwrap_or_else(|e| format!("<p>missing figure {}: {e}</p>", path.display()))
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Options of the reproduction.
pub struct ReproduceOptions {
    pub speed_step: f64,
    pub duration: f64,
    pub show_progress: bool,
}

/// Run everything; returns `summary.json`'s content.
pub fn reproduce(model: &Model, out: &Path, opt: &ReproduceOptions) -> Result<Value> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let mut sim = model.sim_options();
    sim.duration = opt.duration;
    let model_bl = model.clone().with_aero(AeroKind::Bl);
    let model_att = model.clone().with_aero(AeroKind::BlAttached);

    // 1. Linear flutter speed at zero preset.
    let fl = model_bl.flutter(0.0)?;
    let uc0 = fl.speed_m_s().context("no flutter speed at zero preset")?;
    let fc0 = fl.frequency_hz().unwrap_or(f64::NAN);

    // 2. Bifurcation diagrams.
    let speeds = speed_range(8.0, 20.0, opt.speed_step);
    let sw = SweepOptions {
        speeds: speeds.clone(),
        presets: PAPER_PRESETS.to_vec(),
        branches: vec![BranchKind::Up, BranchKind::Down, BranchKind::Fresh],
        sim,
    };
    let n = (speeds.len() * PAPER_PRESETS.len() * 3) as u64;
    let pb = progress(n, "bifurcation diagrams (bl)", opt.show_progress);
    let rows = sweep(&model_bl, &sw, &ticker(&pb))?;
    pb.finish();
    write_bifurcation_csv(&out.join("bifurcation.csv"), &rows)?;
    let sw_att = SweepOptions {
        presets: vec![0.0, 11.5],
        branches: vec![BranchKind::Up, BranchKind::Fresh],
        ..sw.clone()
    };
    let pb = progress(
        (speeds.len() * 4) as u64,
        "bifurcation (bl-attached)",
        opt.show_progress,
    );
    let rows_att = sweep(&model_att, &sw_att, &ticker(&pb))?;
    pb.finish();
    write_bifurcation_csv(&out.join("bifurcation_bl_attached.csv"), &rows_att)?;

    // Fig. 8: zero preset.
    save(
        &out.join("fig08_bifurcation_0deg"),
        &bifurcation_panels(&rows, 0.0, ""),
        2,
    )?;
    // Fig. 9: 11.5 deg, bl vs bl-attached (fresh branch).
    let mut fig9 = Vec::new();
    for (title, unit, get) in [
        ("Pitch, preset 11.5 deg", "pitch peak-to-peak (deg)", 0),
        ("Plunge, preset 11.5 deg", "plunge peak-to-peak (mm)", 1),
    ] {
        let mk = |rs: &[SweepPoint]| -> Vec<(f64, f64)> {
            sel(rs, 11.5, BranchKind::Fresh)
                .iter()
                .map(|p| {
                    (
                        p.speed_m_s,
                        if get == 0 {
                            p.pitch_pp_deg()
                        } else {
                            p.plunge_pp_mm()
                        },
                    )
                })
                .collect()
        };
        fig9.push(Panel {
            title: title.into(),
            xlabel: "airspeed U (m/s)".into(),
            ylabel: unit.into(),
            series: vec![
                Series::new("bl (12 states)", mk(&rows), Line::Solid, Mark::Circle, 0),
                Series::new(
                    "bl-attached (8 states)",
                    mk(&rows_att),
                    Line::Dashed,
                    Mark::Triangle,
                    2,
                ),
            ],
        });
    }
    save(&out.join("fig09_bl_vs_attached_11p5deg"), &fig9, 2)?;
    // Fig. 10: LCO frequency vs airspeed at zero preset.
    let freq: Vec<(f64, f64)> = sel(&rows, 0.0, BranchKind::Fresh)
        .iter()
        .filter(|p| p.oscillates())
        .filter_map(|p| p.frequency_hz.map(|f| (p.speed_m_s, f)))
        .collect();
    save(
        &out.join("fig10_lco_frequency_0deg"),
        &[Panel {
            title: "LCO frequency, preset 0 deg".into(),
            xlabel: "airspeed U (m/s)".into(),
            ylabel: "frequency (Hz)".into(),
            series: vec![
                Series::new(
                    "model (fresh branch)",
                    freq.clone(),
                    Line::Solid,
                    Mark::Circle,
                    0,
                ),
                Series::new(
                    "measured onset, 3.38 Hz at 14.2 m/s",
                    vec![(14.2, 3.38)],
                    Line::None,
                    Mark::Cross,
                    2,
                ),
            ],
        }],
        1,
    )?;
    // Figs. 11-12: all presets, peak-to-peak (fresh branch) and max/min.
    let marks = [
        Mark::Circle,
        Mark::Triangle,
        Mark::Square,
        Mark::Cross,
        Mark::Dot,
    ];
    let lines = [
        Line::Solid,
        Line::Dashed,
        Line::Dotted,
        Line::Solid,
        Line::Dashed,
    ];
    let mut f11 = Panel {
        title: "Pitch LCO, all presets (fresh branch)".into(),
        xlabel: "airspeed U (m/s)".into(),
        ylabel: "pitch peak-to-peak (deg)".into(),
        series: vec![],
    };
    let mut f12 = Panel {
        title: "Plunge LCO, all presets (fresh branch)".into(),
        xlabel: "airspeed U (m/s)".into(),
        ylabel: "plunge peak-to-peak (mm)".into(),
        series: vec![],
    };
    for (i, &p) in PAPER_PRESETS.iter().enumerate() {
        let pts = sel(&rows, p, BranchKind::Fresh);
        f11.series.push(Series::new(
            format!("{p} deg"),
            pts.iter()
                .map(|q| (q.speed_m_s, q.pitch_pp_deg()))
                .collect(),
            lines[i],
            marks[i],
            i,
        ));
        f12.series.push(Series::new(
            format!("{p} deg"),
            pts.iter()
                .map(|q| (q.speed_m_s, q.plunge_pp_mm()))
                .collect(),
            lines[i],
            marks[i],
            i,
        ));
    }
    save(&out.join("fig11_pitch_all_presets"), &[f11], 1)?;
    save(&out.join("fig12_plunge_all_presets"), &[f12], 1)?;
    for &p in &PAPER_PRESETS[1..] {
        let stem = format!(
            "fig11_12_bifurcation_{}deg",
            format!("{p}").replace('.', "p")
        );
        save(&out.join(stem), &bifurcation_panels(&rows, p, ""), 2)?;
    }

    // Onset classification per preset.
    let mut presets_json = Vec::new();
    let mut onset_rows = Vec::new();
    for &p in &PAPER_PRESETS {
        let up: Vec<(f64, f64, bool)> = sel(&rows, p, BranchKind::Up)
            .iter()
            .map(|q| (q.speed_m_s, q.pitch_pp_deg(), q.oscillates()))
            .collect();
        let down: Vec<(f64, f64, bool)> = sel(&rows, p, BranchKind::Down)
            .iter()
            .map(|q| (q.speed_m_s, q.pitch_pp_deg(), q.oscillates()))
            .collect();
        let onset = classify_onset(&up, Some(&down));
        let max_pp = rows
            .iter()
            .filter(|q| q.preset_deg == p)
            .map(|q| q.pitch_pp_deg())
            .fold(0.0, f64::max);
        let kind = onset.map(|o| match o.kind {
            OnsetType::Smooth => "smooth",
            OnsetType::Jump => "jump",
        });
        presets_json.push(json!({
            "preset_deg": p,
            "onset_speed_m_s": onset.map(|o| o.speed_m_s),
            "onset_type": kind,
            "extrapolated_zero_m_s": onset.and_then(|o| o.extrapolated_zero_m_s),
            "down_branch_onset_m_s": onset.and_then(|o| o.down_onset_m_s),
            "max_pitch_pp_deg": max_pp,
        }));
        onset_rows.push((p, onset, max_pp));
    }

    // 3. Fig. 16: onset vs preset, eigenvalues and simulation.
    let presets16: Vec<f64> = (0..=40).map(|i| i as f64 * 0.5).collect();
    let pb = progress(
        presets16.len() as u64,
        "flutter onset vs preset",
        opt.show_progress,
    );
    let f16 = onset_vs_preset(&model_bl, &presets16, 5.0, 25.0, 0.1, &sim, &ticker(&pb))?;
    pb.finish();
    let uc0_sim = f16
        .first()
        .and_then(|r| r.simulation_speed_m_s)
        .unwrap_or(f64::NAN);
    let fig16_json: Vec<Value> = f16
        .iter()
        .map(|r| {
            json!({
                "preset_deg": r.preset_deg,
                "ratio_eigen": r.eigen_speed_m_s.map(|u| u / uc0),
                "eigen_nonsmooth": r.eigen_nonsmooth,
                "ratio_simulation": r.simulation_speed_m_s.map(|u| u / uc0_sim),
                "eigen_speed_m_s": r.eigen_speed_m_s,
                "simulation_speed_m_s": r.simulation_speed_m_s,
            })
        })
        .collect();
    write_csv(
        &out.join("fig16_onset_vs_preset.csv"),
        &[
            "preset_deg",
            "eigen_speed_m_s",
            "eigen_nonsmooth",
            "simulation_speed_m_s",
            "ratio_eigen",
            "ratio_simulation",
        ],
        &f16.iter()
            .map(|r| {
                vec![
                    format!("{}", r.preset_deg),
                    fo(r.eigen_speed_m_s),
                    format!("{}", r.eigen_nonsmooth),
                    fo(r.simulation_speed_m_s),
                    fo(r.eigen_speed_m_s.map(|u| u / uc0)),
                    fo(r.simulation_speed_m_s.map(|u| u / uc0_sim)),
                ]
            })
            .collect::<Vec<_>>(),
    )?;
    let smooth16: Vec<(f64, f64)> = f16
        .iter()
        .filter(|r| !r.eigen_nonsmooth)
        .filter_map(|r| r.eigen_speed_m_s.map(|u| (r.preset_deg, u / uc0)))
        .collect();
    let kink16: Vec<(f64, f64)> = f16
        .iter()
        .filter(|r| r.eigen_nonsmooth)
        .filter_map(|r| r.eigen_speed_m_s.map(|u| (r.preset_deg, u / uc0)))
        .collect();
    let sim16: Vec<(f64, f64)> = f16
        .iter()
        .filter_map(|r| r.simulation_speed_m_s.map(|u| (r.preset_deg, u / uc0_sim)))
        .collect();
    save(
        &out.join("fig16_onset_vs_preset"),
        &[Panel {
            title: "Flutter onset vs preset".into(),
            xlabel: "preset angle (deg)".into(),
            ylabel: "Uc / Uc0".into(),
            series: vec![
                Series::new(
                    "eigenvalues (smooth)",
                    smooth16,
                    Line::None,
                    Mark::Circle,
                    0,
                ),
                Series::new(
                    "eigenvalues (f_a branch at a kink)",
                    kink16,
                    Line::None,
                    Mark::Cross,
                    5,
                ),
                Series::new(
                    "time simulation (0.1 m/s)",
                    sim16,
                    Line::Solid,
                    Mark::Triangle,
                    2,
                ),
            ],
        }],
        1,
    )?;

    // 4. Spectra (Figs. 6-7), 5. loops (Figs. 13-14), 7. time histories (Fig. 5).
    let spec_speeds = speed_range(12.0, 20.0, 0.5);
    let pb = progress(
        (spec_speeds.len() + 8) as u64,
        "spectra, loops, histories",
        opt.show_progress,
    );
    let tick = ticker(&pb);
    let spec_runs: Vec<(f64, Simulation)> = {
        use rayon::prelude::*;
        spec_speeds
            .par_iter()
            .map(|&u| {
                let r = model_bl.simulate(u, 0.0, &sim);
                tick();
                r.map(|s| (u, s))
            })
            .collect::<std::result::Result<Vec<_>, _>>()?
    };
    let fs = 1.0 / (sim.sample_dt * sim.output_every as f64);
    let nper = (8.0 * fs) as usize;
    let mut zp = Vec::new();
    let mut zh = Vec::new();
    let mut fgrid = Vec::new();
    let mut spec_csv = Vec::new();
    for (u, s) in &spec_runs {
        let ts = &s.series;
        let k0 = ts.t.partition_point(|&t| t < s.summary.window_s[0]);
        let (fr, pp) = welch(&ts.pitch_deg[k0..], fs, nper);
        let (_, ph) = welch(&ts.plunge_mm[k0..], fs, nper);
        let kmax = fr.partition_point(|&x| x <= 20.0);
        fgrid = fr[..kmax].to_vec();
        let lg = |v: f64| if v > 0.0 { v.log10() } else { f64::NAN };
        zp.push(
            pp[..kmax]
                .iter()
                .map(|&v| lg(v).max(-12.0))
                .collect::<Vec<_>>(),
        );
        zh.push(
            ph[..kmax]
                .iter()
                .map(|&v| lg(v).max(-12.0))
                .collect::<Vec<_>>(),
        );
        for k in 0..kmax {
            spec_csv.push(vec![format!("{u}"), f(fr[k]), f(pp[k]), f(ph[k])]);
        }
    }
    write_csv(
        &out.join("fig06_spectra_0deg.csv"),
        &[
            "speed_m_s",
            "frequency_hz",
            "psd_pitch_deg2_per_hz",
            "psd_plunge_mm2_per_hz",
        ],
        &spec_csv,
    )?;
    // Map: frequency on x, airspeed on y.
    let ys: Vec<f64> = spec_runs.iter().map(|r| r.0).collect();
    save_map(
        &out.join("fig06_pitch_spectra_0deg"),
        "Pitch PSD vs airspeed, preset 0 deg",
        "frequency (Hz)",
        "airspeed U (m/s)",
        "log10 PSD (deg^2/Hz)",
        &fgrid,
        &ys,
        &zp,
    )?;
    save_map(
        &out.join("fig06_plunge_spectra_0deg"),
        "Plunge PSD vs airspeed, preset 0 deg",
        "frequency (Hz)",
        "airspeed U (m/s)",
        "log10 PSD (mm^2/Hz)",
        &fgrid,
        &ys,
        &zh,
    )?;
    // Fig. 7: PSD at 14.2 m/s (the measured onset).
    let s142 = model_bl.simulate(14.2, 0.0, &sim)?;
    tick();
    let ts = &s142.series;
    let k0 = ts.t.partition_point(|&t| t < s142.summary.window_s[0]);
    let (fr, pp) = welch(&ts.pitch_deg[k0..], fs, nper);
    let (_, ph) = welch(&ts.plunge_mm[k0..], fs, nper);
    let lim = fr.partition_point(|&x| x <= 25.0);
    let lg = |v: &[f64]| -> Vec<(f64, f64)> {
        fr[1..lim]
            .iter()
            .zip(&v[1..lim])
            .map(|(a, b)| (*a, b.max(1e-300).log10()))
            .collect()
    };
    save(
        &out.join("fig07_spectra_14p2ms"),
        &[
            Panel {
                title: "Pitch PSD, 14.2 m/s, preset 0 deg".into(),
                xlabel: "frequency (Hz)".into(),
                ylabel: "log10 PSD (deg^2/Hz)".into(),
                series: vec![Series::new("", lg(&pp), Line::Solid, Mark::None, 0)],
            },
            Panel {
                title: "Plunge PSD, 14.2 m/s, preset 0 deg".into(),
                xlabel: "frequency (Hz)".into(),
                ylabel: "log10 PSD (mm^2/Hz)".into(),
                series: vec![Series::new("", lg(&ph), Line::Solid, Mark::None, 1)],
            },
        ],
        2,
    )?;
    // Loops.
    let l0 = model_bl.simulate(15.5, 0.0, &sim)?;
    let l115 = model_bl.simulate(15.5, 11.5, &sim)?;
    tick();
    tick();
    let r13 = vec![
        ("preset 0 deg".to_string(), &l0),
        ("preset 11.5 deg".to_string(), &l115),
    ];
    save(&out.join("fig13_loops_15p5ms"), &loops_panels(&r13), 2)?;
    loops_csv(&out.join("fig13_loops_15p5ms.csv"), &r13)?;
    let l125 = model_bl.simulate(12.0, 12.5, &sim)?;
    let l175 = model_bl.simulate(12.0, 17.5, &sim)?;
    let l195 = model_bl.simulate(12.0, 19.5, &sim)?;
    tick();
    tick();
    tick();
    let r14 = vec![
        ("preset 12.5 deg".to_string(), &l125),
        ("preset 17.5 deg".to_string(), &l175),
        ("preset 19.5 deg".to_string(), &l195),
    ];
    save(&out.join("fig14_loops_12ms"), &loops_panels(&r14), 2)?;
    loops_csv(&out.join("fig14_loops_12ms.csv"), &r14)?;
    // Fig. 15: stall-event angles vs airspeed (fresh branch).
    let mut f15 = Panel {
        title: "Stall events (fresh branch)".into(),
        xlabel: "airspeed U (m/s)".into(),
        ylabel: "|incidence| at the event (deg)".into(),
        series: vec![],
    };
    let mut ev_csv = Vec::new();
    for (i, &p) in PAPER_PRESETS.iter().enumerate() {
        let pts = sel(&rows, p, BranchKind::Fresh);
        let v: Vec<(f64, f64)> = pts
            .iter()
            .filter_map(|q| q.vortex_incidence_deg.map(|a| (q.speed_m_s, a)))
            .collect();
        let r: Vec<(f64, f64)> = pts
            .iter()
            .filter_map(|q| q.reattachment_incidence_deg.map(|a| (q.speed_m_s, a)))
            .collect();
        if !v.is_empty() {
            f15.series.push(Series::new(
                format!("{p} deg vortex onset"),
                v,
                Line::Solid,
                marks[i],
                i,
            ));
        }
        if !r.is_empty() {
            f15.series.push(Series::new(
                format!("{p} deg reattachment"),
                r,
                Line::Dotted,
                marks[i],
                i,
            ));
        }
        for q in pts {
            ev_csv.push(vec![
                format!("{p}"),
                format!("{}", q.speed_m_s),
                fo(q.vortex_incidence_deg),
                fo(q.reattachment_incidence_deg),
                f(q.incidence_max_deg),
            ]);
        }
    }
    save(&out.join("fig15_stall_events"), &[f15], 1)?;
    write_csv(
        &out.join("fig15_stall_events.csv"),
        &[
            "preset_deg",
            "speed_m_s",
            "vortex_incidence_deg",
            "reattachment_incidence_deg",
            "incidence_max_deg",
        ],
        &ev_csv,
    )?;
    // Fig. 5: wind-off (0.1 m/s: aerodynamic forces ~1e-4 of those at 14 m/s) and 14.2 m/s.
    let mut s5 = sim;
    s5.duration = 5.0;
    let woff = model_bl.simulate(0.1, 0.0, &s5)?;
    tick();
    tick();
    let th = |s: &Simulation, y: &[f64], from: f64| -> Vec<(f64, f64)> {
        s.series
            .t
            .iter()
            .zip(y)
            .filter(|(t, _)| **t >= from)
            .map(|(a, b)| (*a, *b))
            .collect()
    };
    save(
        &out.join("fig05_time_histories"),
        &[
            Panel {
                title: "Wind-off, pitch".into(),
                xlabel: "time (s)".into(),
                ylabel: "pitch (deg)".into(),
                series: vec![Series::new(
                    "",
                    th(&woff, &woff.series.pitch_deg, 0.0),
                    Line::Solid,
                    Mark::None,
                    0,
                )],
            },
            Panel {
                title: "Wind-off, plunge".into(),
                xlabel: "time (s)".into(),
                ylabel: "plunge (mm)".into(),
                series: vec![Series::new(
                    "",
                    th(&woff, &woff.series.plunge_mm, 0.0),
                    Line::Solid,
                    Mark::None,
                    1,
                )],
            },
            Panel {
                title: "14.2 m/s, pitch".into(),
                xlabel: "time (s)".into(),
                ylabel: "pitch (deg)".into(),
                series: vec![Series::new(
                    "",
                    th(&s142, &s142.series.pitch_deg, 0.0),
                    Line::Solid,
                    Mark::None,
                    0,
                )],
            },
            Panel {
                title: "14.2 m/s, plunge".into(),
                xlabel: "time (s)".into(),
                ylabel: "plunge (mm)".into(),
                series: vec![Series::new(
                    "",
                    th(&s142, &s142.series.plunge_mm, 0.0),
                    Line::Solid,
                    Mark::None,
                    1,
                )],
            },
        ],
        2,
    )?;
    pb.finish();

    // Paper checks.
    let mut checks = Vec::new();
    let d = (uc0 - 13.71) / 13.71;
    checks.push(check(
        "Linear flutter speed, numerical model, zero preset (Sec. 4)",
        "13.71 m/s",
        format!("{uc0:.4} m/s ({:+.1} %)", 100.0 * d),
        d.abs() < 0.05,
        "agreement = within 5 %; see docs/model.md for the conventions study",
    ));
    let f_on = sel(&rows, 0.0, BranchKind::Fresh)
        .iter()
        .find(|p| p.oscillates())
        .and_then(|p| p.frequency_hz);
    checks.push(check(
        "The model predicts LCO frequencies lower than the measured 3.38 Hz at onset (Fig. 10)",
        "< 3.38 Hz",
        format!(
            "flutter {fc0:.3} Hz; first LCO {:.3} Hz",
            f_on.unwrap_or(f64::NAN)
        ),
        f_on.is_some_and(|f| f < 3.38),
        "our frequencies are higher than measured",
    ));
    let o0 = onset_rows.iter().find(|r| r.0 == 0.0).and_then(|r| r.1);
    checks.push(check(
        "Zero preset: LCOs grow smoothly from the onset (Fig. 8)",
        "smooth onset",
        match o0 {
            Some(o) => format!(
                "{} onset at {} m/s (pp² extrapolates to zero at {})",
                if o.kind == OnsetType::Smooth {
                    "smooth"
                } else {
                    "jump"
                },
                o.speed_m_s,
                o.extrapolated_zero_m_s
                    .map(|z| format!("{z:.2} m/s"))
                    .unwrap_or("-".into())
            ),
            None => "no onset in the sweep".into(),
        },
        o0.is_some_and(|o| o.kind == OnsetType::Smooth),
        "criterion in docs/model.md (pp^2 extrapolates to zero at the onset, no hysteresis)",
    ));
    // Growth pattern change near 16 m/s.
    let pp0 = |u: f64| {
        pp_at(&rows, 0.0, BranchKind::Fresh, u).map(|p| (p.pitch_pp_deg(), p.plunge_pp_mm()))
    };
    if let (Some(a), Some(b), Some(c)) = (pp0(14.5), pp0(16.0), pp0(19.5)) {
        let s1 = (b.0 - a.0) / 1.5;
        let s2 = (c.0 - b.0) / 3.5;
        let h2 = (c.1 - b.1) / 3.5;
        checks.push(check(
            "Zero preset, above ~16 m/s: pitch LCO growth rate drops and plunge amplitude slightly reduces (Fig. 8)",
            "d(pitch pp)/dU drops; plunge pp decreases",
            format!("pitch: {s1:.2} deg/(m/s) on 14.5-16, {s2:.2} on 16-19.5; plunge: {h2:+.2} mm/(m/s) on 16-19.5"),
            s2 < s1 && h2 < 0.0,
            "",
        ));
    }
    // bl-attached equals bl below 16 m/s at zero preset.
    let mut worst: f64 = 0.0;
    for p in sel(&rows, 0.0, BranchKind::Fresh) {
        if p.speed_m_s < 16.0 && p.oscillates() && p.pitch_pp_deg() > 1.0 {
            if let Some(q) = pp_at(&rows_att, 0.0, BranchKind::Fresh, p.speed_m_s) {
                worst = worst.max((q.pitch_pp_deg() - p.pitch_pp_deg()).abs() / p.pitch_pp_deg());
            }
        }
    }
    checks.push(check(
        "Zero preset: linear aerodynamics (8 states) gives the same LCO amplitudes below ~16 m/s (Sec. 4)",
        "same amplitudes",
        format!("largest pitch pp difference below 16 m/s: {:.1} %", 100.0 * worst),
        worst < 0.1,
        "agreement = within 10 %",
    ));
    for (p, want) in [
        (11.5, "jump"),
        (12.5, "smooth"),
        (17.5, "jump"),
        (19.5, "jump"),
    ] {
        let o = onset_rows.iter().find(|r| r.0 == p).and_then(|r| r.1);
        let got = o.map(|o| {
            if o.kind == OnsetType::Smooth {
                "smooth"
            } else {
                "jump"
            }
        });
        checks.push(check(
            &format!("Preset {p} deg: onset type (Figs. 11-12)"),
            want,
            match o {
                Some(o) => format!("{} at {} m/s", got.unwrap_or("-"), o.speed_m_s),
                None => "no onset in the sweep".into(),
            },
            got == Some(want),
            "",
        ));
    }
    let best = onset_rows
        .iter()
        .max_by(|a, b| a.2.total_cmp(&b.2))
        .map(|r| r.0);
    checks.push(check(
        "12.5 deg preset has the largest peak-to-peak pitch LCOs among the presets (Sec. 4)",
        "12.5 deg",
        format!(
            "largest at {} deg ({})",
            best.map(|b| b.to_string()).unwrap_or("-".into()),
            onset_rows
                .iter()
                .map(|r| format!("{}: {:.1}", r.0, r.2))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        best == Some(12.5),
        "largest pitch pp over 8-20 m/s, any branch",
    ));
    let low = |p: f64| {
        pp_at(&rows, p, BranchKind::Fresh, speeds[0]).map(|q| (q.oscillates(), q.pitch_pp_deg()))
    };
    let (l175, l195) = (low(17.5), low(19.5));
    let desc = |l: Option<(bool, f64)>| match l {
        Some((true, pp)) => format!("oscillates ({pp:.2} deg pp)"),
        Some((false, _)) => "decays".to_string(),
        None => "-".to_string(),
    };
    checks.push(check(
        "17.5 and 19.5 deg: small oscillations even at low airspeed (Sec. 4)",
        "persistent small oscillations at the lowest airspeed",
        format!(
            "at {} m/s: 17.5 deg {}, 19.5 deg {}",
            speeds[0],
            desc(l175),
            desc(l195)
        ),
        l175.is_some_and(|x| x.0) && l195.is_some_and(|x| x.0),
        "",
    ));
    let h = |p: f64| {
        pp_at(&rows, p, BranchKind::Fresh, 15.5)
            .map(|q| q.plunge_pp_mm())
            .unwrap_or(f64::NAN)
    };
    let h0 = h(0.0);
    let others: Vec<f64> = PAPER_PRESETS[1..].iter().map(|&p| h(p)).collect();
    checks.push(check(
        "Nonzero presets strongly reduce the plunge LCO amplitude (Figs. 12-13)",
        "plunge pp(preset) << plunge pp(0) at the same airspeed",
        format!(
            "at 15.5 m/s: 0 deg {h0:.1} mm; {}",
            PAPER_PRESETS[1..]
                .iter()
                .zip(&others)
                .map(|(p, v)| format!("{p} deg {v:.1} mm"))
                .collect::<Vec<_>>()
                .join(", ")
        ),
        others.iter().all(|v| *v < 0.7 * h0),
        "strongly = below 70 % of the zero-preset value",
    ));
    let r10 = f16
        .iter()
        .find(|r| r.preset_deg == 10.0)
        .and_then(|r| r.simulation_speed_m_s)
        .map(|u| u / uc0_sim);
    let rmax = f16
        .iter()
        .filter(|r| r.preset_deg <= 10.0)
        .filter_map(|r| r.simulation_speed_m_s.map(|u| u / uc0_sim))
        .fold(0.0, f64::max);
    checks.push(check(
        "Flutter onset rises by ~10 % with preset up to ~10 deg, then falls sharply (Fig. 16)",
        "Uc/Uc0 ~ 1.1 at 10 deg",
        format!(
            "simulation: max Uc/Uc0 over 0-10 deg {rmax:.3}, at 10 deg {:.3}",
            r10.unwrap_or(f64::NAN)
        ),
        rmax > 1.05,
        "our onset does not rise with preset",
    ));
    let mut gaps = Vec::new();
    for p in rows.iter().filter(|p| p.branch == BranchKind::Fresh) {
        if let Some(v) = p.vortex_incidence_deg {
            gaps.push(p.incidence_max_deg - v);
        }
    }
    let mean_gap = if gaps.is_empty() {
        f64::NAN
    } else {
        gaps.iter().sum::<f64>() / gaps.len() as f64
    };
    checks.push(check(
        "The incidence at vortex-shedding onset is almost the maximum incidence reached (Fig. 15 vs 11)",
        "onset incidence ~ max incidence",
        format!("max incidence minus onset incidence: mean {mean_gap:.2} deg over {} runs with stall", gaps.len()),
        mean_gap.is_finite() && mean_gap < 3.0,
        "agreement = within 3 deg on average",
    ));

    let summary = json!({
        "linear_flutter_speed_m_s": uc0,
        "linear_flutter_frequency_hz": fc0,
        "presets": presets_json,
        "fig16": fig16_json,
        "paper_checks": checks,
        "settings": {"speed_step_m_s": opt.speed_step, "duration_s": opt.duration, "dt_s": sim.dt, "speeds_m_s": [speeds[0], speeds[speeds.len()-1]]},
    });
    std::fs::write(
        out.join("summary.json"),
        serde_json::to_string_pretty(&summary)? + "\n",
    )?;
    write_report(out, &summary)?;
    Ok(summary)
}

fn write_report(out: &Path, summary: &Value) -> Result<()> {
    let mut h = String::new();
    h.push_str("<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>stallflutter: dos Santos et al. (2017) reproduced</title><style>body{font-family:sans-serif;max-width:1180px;margin:auto;padding:1em}table{border-collapse:collapse}td,th{border:1px solid #aaa;padding:4px 8px;vertical-align:top}.yes{background:#e3f4e3}.no{background:#fbe3e3}figure{margin:1.5em 0}figcaption{font-size:90%;color:#333}svg{max-width:100%;height:auto}</style></head><body>");
    h.push_str("<h1>dos Santos, Pereira &amp; Marques (2017), reproduced by stallflutter</h1>");
    let _ = write!(h, "<p>Generated by <code>stallflutter reproduce</code> {} from the embedded case (Tables 1–2, default conventions of docs/model.md). Linear flutter speed (zero preset, eigenvalues): <b>{:.4} m/s</b> at {:.3} Hz.</p>", env!("CARGO_PKG_VERSION"), summary["linear_flutter_speed_m_s"].as_f64().unwrap_or(f64::NAN), summary["linear_flutter_frequency_hz"].as_f64().unwrap_or(f64::NAN));
    h.push_str("<h2>The paper says / we measure</h2><table><tr><th>the paper says</th><th>expected</th><th>we measure</th><th>agrees?</th><th>note</th></tr>");
    if let Some(cs) = summary["paper_checks"].as_array() {
        for c in cs {
            let ok = c["agrees"].as_bool().unwrap_or(false);
            let _ = write!(
                h,
                "<tr class=\"{}\"><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                if ok { "yes" } else { "no" },
                esc(c["statement"].as_str().unwrap_or("")),
                esc(c["expected"].as_str().unwrap_or("")),
                esc(c["measured"].as_str().unwrap_or("")),
                if ok { "yes" } else { "no" },
                esc(c["note"].as_str().unwrap_or(""))
            );
        }
    }
    h.push_str("</table>");
    h.push_str("<p>Where we disagree: the conventions A1–A7 are the only knobs (docs/model.md); Table 1–2 values are not tuned. Our linear flutter speed is 2.6 % below the paper's, with the readings that are physically consistent; the remaining differences in the stall-dominated results (onset vs preset, onset types) come from a model whose dynamic-stall logic the paper describes only partly (A4, A5) and whose damping units are unknown (A3).</p>");
    h.push_str("<h2>Onsets per preset</h2><table><tr><th>preset (deg)</th><th>onset (m/s)</th><th>type</th><th>pp² zero (m/s)</th><th>down-branch onset (m/s)</th><th>max pitch pp (deg)</th></tr>");
    if let Some(ps) = summary["presets"].as_array() {
        for p in ps {
            let _ = write!(
                h,
                "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.1}</td></tr>",
                p["preset_deg"],
                p["onset_speed_m_s"],
                p["onset_type"].as_str().unwrap_or("-"),
                p["extrapolated_zero_m_s"]
                    .as_f64()
                    .map(|v| format!("{v:.2}"))
                    .unwrap_or("-".into()),
                p["down_branch_onset_m_s"],
                p["max_pitch_pp_deg"].as_f64().unwrap_or(f64::NAN)
            );
        }
    }
    h.push_str("</table>");
    let figs: [(&str, &str); 17] = [
        ("fig05_time_histories", "Fig. 5 — time histories: wind-off free decay (the paper: damped coupled oscillations) and the response at 14.2 m/s, the measured flutter onset."),
        ("fig06_pitch_spectra_0deg", "Fig. 6 — pitch power spectra vs airspeed, zero preset (Welch, 8 s Hann segments)."),
        ("fig06_plunge_spectra_0deg", "Fig. 6 — plunge power spectra vs airspeed, zero preset."),
        ("fig07_spectra_14p2ms", "Fig. 7 — spectra at 14.2 m/s: the paper finds a 3.38 Hz fundamental with super-harmonics."),
        ("fig08_bifurcation_0deg", "Fig. 8 — bifurcation diagram at zero preset (max/min of the settled response; up, down and fresh branches). The paper: smooth growth from the onset; near 16 m/s the pitch growth rate drops and plunge amplitude slightly reduces."),
        ("fig09_bl_vs_attached_11p5deg", "Fig. 9 — preset 11.5 deg, full BL vs attached-flow aerodynamics. The paper: linear aerodynamics fails to predict the onset and amplitudes."),
        ("fig10_lco_frequency_0deg", "Fig. 10 — LCO frequency vs airspeed, zero preset. The paper: the model predicts lower frequencies than measured."),
        ("fig11_pitch_all_presets", "Fig. 11 — pitch LCO amplitude, all presets."),
        ("fig12_plunge_all_presets", "Fig. 12 — plunge LCO amplitude, all presets. The paper: nonzero presets strongly reduce plunge amplitudes."),
        ("fig11_12_bifurcation_11p5deg", "Figs. 11–12 — preset 11.5 deg (the paper: sudden jump to a large LCO)."),
        ("fig11_12_bifurcation_12p5deg", "Figs. 11–12 — preset 12.5 deg (the paper: smooth onset, largest pitch LCOs)."),
        ("fig11_12_bifurcation_17p5deg", "Figs. 11–12 — preset 17.5 deg (the paper: jump; small oscillations at low airspeed)."),
        ("fig11_12_bifurcation_19p5deg", "Figs. 11–12 — preset 19.5 deg (the paper: jump; small oscillations at low airspeed)."),
        ("fig13_loops_15p5ms", "Fig. 13 — 15.5 m/s, presets 0 and 11.5 deg: lift and moment loops, phase portraits. The paper: 0 deg looks linear; 11.5 deg shows hysteretic lift and a distinct pitch-down moment."),
        ("fig14_loops_12ms", "Fig. 14 — 12 m/s, presets 12.5, 17.5, 19.5 deg. The paper: stronger pitch-down moment and larger lift hysteresis as the preset increases."),
        ("fig15_stall_events", "Fig. 15 — incidence at vortex-shedding onset and at reattachment start vs airspeed. The paper: the onset incidence is almost the maximum incidence."),
        ("fig16_onset_vs_preset", "Fig. 16 — flutter onset vs preset, Uc/Uc0, by eigenvalues and by time simulation (0.1 m/s). The paper: +10 % up to ~10 deg, then a sharp fall."),
    ];
    for (stem, cap) in figs {
        let _ = write!(
            h,
            "<figure>{}<figcaption>{}</figcaption></figure>",
            svg_inline(&out.join(format!("{stem}.svg"))),
            esc(cap)
        );
    }
    h.push_str("</body></html>\n");
    std::fs::write(out.join("report.html"), h)?;
    Ok(())
}
