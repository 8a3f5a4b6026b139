//! `stallflutter`: command-line front end of the stallflutter library.

use anyhow::Result;
use clap::{Args, Parser, Subcommand};
use stallflutter::aero::FlowPhase;
use stallflutter::integrate::Simulation;
use stallflutter::paper::Settings;
use stallflutter::records::SimulationRecord;
use stallflutter::sweep::{speed_range, BranchKind, SweepOptions};
use stallflutter::{AeroKind, Case, Model};
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Print to the collected stdout ([`output::flush_stdout`] writes it at the end).
macro_rules! out {
    ($($t:tt)*) => { $crate::output::push(&format!($($t)*)) };
}

/// Print a line to the collected stdout.
macro_rules! outln {
    () => { $crate::output::push("\n") };
    ($($t:tt)*) => {{
        $crate::output::push(&format!($($t)*));
        $crate::output::push("\n");
    }};
}

mod continue_cmd;
mod history;
mod measured_cmd;
mod output;
mod pitching;
mod plots;
mod polar_cmd;
mod reproduce;
mod ua_driver_cmd;
mod vg_cmd;

use output::{create_dir, print_json, write_csv, write_json};

#[derive(Parser)]
#[command(
    name = "stallflutter",
    version,
    about = "Nonlinear aeroelastic analysis of airfoil sections: flutter, LCO and dynamic stall",
    long_about = "Nonlinear aeroelastic analysis of a pitch-plunge typical section coupled to the \
                  Beddoes-Leishman dynamic-stall model (dos Santos, Pereira & Marques 2017). \
                  CASE is a TOML case file; without it the paper's case (Tables 1-2) is used."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Linear flutter speed: lowest airspeed where a complex pair crosses into the right half-plane.
    Flutter(FlutterArgs),
    /// Time simulation from an initial disturbance; summary of the settled response.
    Simulate(SimulateArgs),
    /// Static equilibrium and eigenvalues (modal frequencies, damping ratios) at one airspeed;
    /// with --speeds A:B:STEP, the V-g / V-f diagram (modes tracked over airspeed).
    Stability(StabilityArgs),
    /// Bifurcation diagram: settled response vs airspeed for each preset (up, down, fresh branches).
    Sweep(SweepArgs),
    /// Continuation of limit cycles: Hopf points and their type, stable and unstable branches with
    /// Floquet multipliers, folds and other bifurcations.
    Continue(continue_cmd::ContinueArgs),
    /// Regenerate every analysis of dos Santos et al. (2017) on a case: figures, CSV,
    /// summary.json, report.html; with --readings, the readings study (readings.csv).
    Reproduce(ReproduceArgs),
    /// Measured wind-tunnel signals: bifurcation diagram, spectra, Hopf onset estimate.
    Measured {
        #[command(subcommand)]
        command: measured_cmd::MeasuredCommand,
    },
    /// Identify the section from wind-off tests: spring laws, modal frequencies and damping.
    Identify {
        #[command(subcommand)]
        command: measured_cmd::IdentifyCommand,
    },
    /// Prescribed pitching motion (aerodynamic model alone): converged cycle, loops, and the
    /// comparison with a measured frame (NASA TM-84245 CSV).
    Pitching(pitching::PitchingArgs),
    /// Airfoil polar (OpenFAST AirfoilInfo or CSV): table, Cn, f(alpha) from the table, UA
    /// coefficients and the classic Beddoes-Leishman fit.
    Polar(polar_cmd::PolarArgs),
    /// Run an OpenFAST UnsteadyAero driver file (.dvr) and write its output in OpenFAST's format.
    UaDriver(ua_driver_cmd::UaDriverArgs),
    /// Case files.
    Case {
        #[command(subcommand)]
        command: CaseCommand,
    },
}

#[derive(Subcommand)]
enum CaseCommand {
    /// Print the embedded dos Santos et al. (2017) case as TOML, ready to copy and edit.
    Show,
    /// Validate a case file.
    Check {
        /// Case file (TOML).
        case: PathBuf,
    },
}

#[derive(Args)]
struct Common {
    /// Case file (TOML); omitted = the embedded dos Santos et al. (2017) case.
    case: Option<PathBuf>,
    /// Aerodynamic model: `bl` (12 states), `bl-attached` (8 states, linear), `wagner`
    /// (thin airfoil, Jones's Wagner function), `quasi-steady`, `theodorsen` (flutter only),
    /// `ua-bl-gonzalez`, `ua-bl-minnema-pierce` (OpenFAST UnsteadyAero; need [aero.polar];
    /// time domain only).
    #[arg(long, value_parser = parse_aero)]
    aero: Option<AeroKind>,
    /// Print one JSON object on stdout instead of tables.
    #[arg(long)]
    json: bool,
}

#[derive(Args)]
struct FlutterArgs {
    #[command(flatten)]
    common: Common,
    /// Preset angle(s) in degrees (repeatable); default: the case's preset.
    #[arg(long = "preset", allow_negative_numbers = true)]
    presets: Vec<f64>,
}

/// Operating point: airspeed (or reduced velocity) and preset.
#[derive(Args)]
#[command(group(clap::ArgGroup::new("airspeed").required(true).args(["speed", "reduced_velocity"])))]
struct Point {
    /// Airspeed U (m/s).
    #[arg(long, allow_negative_numbers = true)]
    speed: Option<f64>,
    /// Reduced velocity U / (b w_t).
    #[arg(long, allow_negative_numbers = true)]
    reduced_velocity: Option<f64>,
    /// Preset angle (deg); default: the case's preset.
    #[arg(long, allow_negative_numbers = true)]
    preset: Option<f64>,
}

#[derive(Args)]
struct SimulateArgs {
    #[command(flatten)]
    common: Common,
    #[command(flatten)]
    point: Point,
    /// Duration (s); default: the case's.
    #[arg(long, allow_negative_numbers = true)]
    duration: Option<f64>,
    /// Time step (s); default: the case's.
    #[arg(long, allow_negative_numbers = true)]
    dt: Option<f64>,
    /// Write timeseries.csv and summary.json into this folder.
    #[arg(long)]
    out: Option<PathBuf>,
}

#[derive(Args)]
#[command(group(clap::ArgGroup::new("airspeed").required(true).args(["speed", "reduced_velocity", "speeds"])))]
struct StabilityArgs {
    #[command(flatten)]
    common: Common,
    /// Airspeed U (m/s).
    #[arg(long, allow_negative_numbers = true)]
    speed: Option<f64>,
    /// Reduced velocity U / (b w_t).
    #[arg(long, allow_negative_numbers = true)]
    reduced_velocity: Option<f64>,
    /// Preset angle (deg); default: the case's preset.
    #[arg(long, allow_negative_numbers = true)]
    preset: Option<f64>,
    /// V-g / V-f diagram over the airspeeds A:B:STEP (m/s, 0 < A < B, inclusive): every
    /// oscillatory mode tracked by eigenvector continuity, the flutter crossing marked.
    #[arg(long, value_parser = vg_cmd::parse_speeds)]
    speeds: Option<(f64, f64, f64)>,
    /// With --speeds: write vg.csv, vg.json, vg.svg and vg.png into this folder.
    #[arg(long)]
    out: Option<PathBuf>,
}

#[derive(Args)]
#[command(group(clap::ArgGroup::new("airspeeds").required(true).args(["speeds", "reduced_velocities"])))]
struct SweepArgs {
    #[command(flatten)]
    common: Common,
    /// Airspeeds A:B:STEP (m/s), inclusive.
    #[arg(long, value_parser = parse_range)]
    speeds: Option<(f64, f64, f64)>,
    /// Reduced velocities A:B:STEP (U / (b w_t)), inclusive; instead of --speeds.
    #[arg(long, value_parser = parse_range)]
    reduced_velocities: Option<(f64, f64, f64)>,
    /// Preset angle(s) in degrees (repeatable); default: the case's preset.
    #[arg(long = "preset", allow_negative_numbers = true)]
    presets: Vec<f64>,
    /// Branches to run, comma-separated (up, down, fresh).
    #[arg(long, value_delimiter = ',', default_value = "up,down,fresh", value_parser = parse_branch)]
    branches: Vec<BranchKind>,
    /// Simulated duration per point (s); default: the case's.
    #[arg(long, allow_negative_numbers = true)]
    duration: Option<f64>,
    /// Write bifurcation.csv and bifurcation.svg/.png into this folder.
    #[arg(long)]
    out: Option<PathBuf>,
}

#[derive(Args)]
struct ReproduceArgs {
    /// Case file (TOML) with its readings [conventions] and parameters; omitted = the embedded
    /// dos Santos et al. (2017) case. The analyses use the `bl` and `bl-attached` models.
    case: Option<PathBuf>,
    /// Output folder.
    #[arg(long, default_value = "reproduce-out")]
    out: PathBuf,
    /// Airspeed step of the bifurcation diagrams (m/s).
    #[arg(long, default_value_t = 0.25)]
    speed_step: f64,
    /// Simulated duration per run (s).
    #[arg(long, default_value_t = 20.0)]
    duration: f64,
    /// Run the readings study instead: the paper checks for every combination of A1 (2) x
    /// A2 (2) x A3 (4) x A8 (2) applied to the case (32 readings); writes readings.csv and
    /// readings.json into --out.
    #[arg(long)]
    readings: bool,
    /// Leave out the continuation of the LCO branches (the overlays on Figs. 8, 9, 11-12 and
    /// the onset sentences of the report).
    #[arg(long)]
    no_continuation: bool,
    /// Print summary.json (or, with --readings, readings.json) on stdout.
    #[arg(long)]
    json: bool,
}

fn parse_range(s: &str) -> std::result::Result<(f64, f64, f64), String> {
    let parts: Vec<&str> = s.split(':').collect();
    if parts.len() != 3 {
        return Err(format!("expected A:B:STEP, got `{s}`"));
    }
    let v: Vec<f64> = parts
        .iter()
        .map(|p| p.trim().parse::<f64>().map_err(|e| format!("`{p}`: {e}")))
        .collect::<std::result::Result<_, _>>()?;
    let (a, b, st) = (v[0], v[1], v[2]);
    if !(a.is_finite() && b.is_finite() && st.is_finite()) || a <= 0.0 || b < a || st <= 0.0 {
        return Err(format!("need 0 < A <= B and STEP > 0, got `{s}`"));
    }
    if (b - a) / st > 100_000.0 {
        return Err("more than 100000 airspeeds".into());
    }
    Ok((a, b, st))
}

fn parse_branch(s: &str) -> std::result::Result<BranchKind, String> {
    match s.trim() {
        "up" => Ok(BranchKind::Up),
        "down" => Ok(BranchKind::Down),
        "fresh" => Ok(BranchKind::Fresh),
        o => Err(format!("unknown branch `{o}` (expected up, down or fresh)")),
    }
}

fn parse_aero(s: &str) -> std::result::Result<AeroKind, String> {
    s.parse::<AeroKind>().map_err(|e| e.to_string())
}

/// An error caused by the user's input (exit code 2).
#[derive(Debug)]
struct UserError(String);

impl std::fmt::Display for UserError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for UserError {}

pub(crate) fn user(msg: impl Into<String>) -> anyhow::Error {
    UserError(msg.into()).into()
}

/// Exit code of an error (README, `docs/reliability.md`): the library's scheme
/// ([`stallflutter::Error::exit_code`]: 2 input, 3 numerical, 4 I/O, 130 interrupted), 2 for
/// the CLI's own argument errors, 4 for any other I/O error, 1 for anything else (a bug).
fn exit_code(e: &anyhow::Error) -> u8 {
    if let Some(l) = e.downcast_ref::<stallflutter::Error>() {
        return l.exit_code();
    }
    if e.downcast_ref::<UserError>().is_some() {
        return stallflutter::error::EXIT_USER;
    }
    if e.chain()
        .any(|c| c.downcast_ref::<std::io::Error>().is_some())
    {
        return stallflutter::error::EXIT_IO;
    }
    1
}

fn main() -> ExitCode {
    // stdout is written once, at the end, by output::flush_stdout: a failed write (a full
    // disk, a closed pipe) is an I/O error with exit code 4, not a panic or a signal.
    #[cfg(unix)]
    // SAFETY: ignoring SIGPIPE before any thread is started; writes then fail with EPIPE.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_IGN);
    }
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            // --help and --version print on stdout; a failed write must not panic either.
            let code = if e.use_stderr() { 2 } else { 0 };
            let text = e.render().to_string();
            if e.use_stderr() {
                let _ = std::io::stderr().write_all(text.as_bytes());
                return ExitCode::from(code);
            }
            output::push(&text);
            return match output::flush_stdout() {
                Ok(()) => ExitCode::from(code),
                Err(e) => {
                    let _ = writeln!(std::io::stderr(), "error: {e}");
                    ExitCode::from(stallflutter::error::EXIT_IO)
                }
            };
        }
    };
    let result = run(cli);
    // What was printed before an error still goes out.
    let flushed = output::flush_stdout();
    match (result, flushed) {
        (Ok(()), Ok(())) => ExitCode::SUCCESS,
        (Err(e), _) => {
            let _ = writeln!(std::io::stderr(), "error: {e:#}");
            ExitCode::from(exit_code(&e))
        }
        (Ok(()), Err(e)) => {
            let _ = writeln!(std::io::stderr(), "error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Flutter(a) => flutter(a),
        Command::Simulate(a) => simulate(a),
        Command::Stability(a) => stability(a),
        Command::Sweep(a) => sweep_cmd(a),
        Command::Continue(a) => continue_cmd::run(a),
        Command::Reproduce(a) => reproduce_cmd(a),
        Command::Measured { command } => measured_cmd::measured(command),
        Command::Identify { command } => measured_cmd::identify(command),
        Command::Pitching(a) => pitching::run(a),
        Command::Polar(a) => polar_cmd::run(a),
        Command::UaDriver(a) => ua_driver_cmd::run(a),
        Command::Case { command } => match command {
            CaseCommand::Show => {
                out!("{}", stallflutter::case::commented_case_toml());
                Ok(())
            }
            CaseCommand::Check { case } => {
                let c = load_case(Some(&case))?;
                outln!("{}: ok ({})", case.display(), c.name);
                Ok(())
            }
        },
    }
}

pub(crate) fn load_case(path: Option<&Path>) -> Result<Case> {
    match path {
        None => Ok(Case::dos_santos_2017()),
        Some(p) => {
            // Reads the case's [aero.polar] file relative to the case file, too.
            // `path: message` for values (the Python bindings prefix the same way); parse and
            // read errors name the file already. The exit code stays the library error's.
            Case::from_toml_file(p).map_err(|e| {
                if e.field().is_some() {
                    anyhow::Error::from(e).context(p.display().to_string())
                } else {
                    e.into()
                }
            })
        }
    }
}

fn model(c: &Common) -> Result<Model> {
    let case = load_case(c.case.as_deref())?;
    let m = Model::new(&case)?;
    Ok(match c.aero {
        Some(k) => m.with_aero(k),
        None => m,
    })
}

fn airspeed(model: &Model, speed: Option<f64>, v: Option<f64>) -> Result<f64> {
    let u = match (speed, v) {
        (Some(u), _) => u,
        (None, Some(v)) => {
            if !(v.is_finite() && v > 0.0) {
                return Err(user(format!("--reduced-velocity must be > 0, got {v}")));
            }
            model.speed_from_reduced_velocity(v)
        }
        (None, None) => return Err(user("give --speed or --reduced-velocity")),
    };
    if !(u.is_finite() && u > 0.0) {
        return Err(user(format!("--speed must be > 0 m/s, got {u}")));
    }
    Ok(u)
}

fn check_preset(p: f64) -> Result<f64> {
    if p.is_finite() && p.abs() < 90.0 {
        Ok(p)
    } else {
        Err(user(format!(
            "--preset must be within (-90, 90) deg, got {p}"
        )))
    }
}

fn flutter(a: FlutterArgs) -> Result<()> {
    let model = model(&a.common)?;
    let presets = if a.presets.is_empty() {
        vec![model.case().structure.preset_deg]
    } else {
        a.presets.clone()
    };
    for &p in &presets {
        check_preset(p)?;
    }
    let records = model.flutter_records(&presets)?;
    crate::output::check(&records)?;
    if a.common.json {
        return print_json(&records);
    }
    let method = if model.aero_kind() == AeroKind::Theodorsen {
        "p-k method"
    } else {
        "eigenvalues at the static equilibrium"
    };
    outln!(
        "Linear flutter ({} aerodynamics, {method})",
        model.aero_kind().as_str()
    );
    outln!(
        "{:>10}  {:>12}  {:>10}  {:>10}  status",
        "preset deg",
        "U_F (m/s)",
        "U/(b w_t)",
        "f_F (Hz)"
    );
    for r in records.results {
        let (p, status, note) = (r.preset_deg, r.status, &r.note);
        match (r.flutter_speed_m_s, r.reduced_velocity, r.frequency_hz) {
            (Some(u), Some(v), Some(f)) => {
                outln!("{p:>10.2}  {u:>12.4}  {v:>10.4}  {f:>10.4}  {status}")
            }
            _ => outln!(
                "{p:>10.2}  {:>12}  {:>10}  {:>10}  {status}: {note}",
                "-",
                "-",
                "-"
            ),
        }
    }
    Ok(())
}

fn simulate(a: SimulateArgs) -> Result<()> {
    let model = model(&a.common)?;
    let speed = airspeed(&model, a.point.speed, a.point.reduced_velocity)?;
    let preset = check_preset(a.point.preset.unwrap_or(model.case().structure.preset_deg))?;
    let mut opt = model.run_options(a.duration, a.dt)?;
    // Without --out no series is kept: the summary is computed on the fly, in memory that
    // does not grow with the duration.
    opt.store_series = a.out.is_some();
    let sim = model.simulate(speed, preset, &opt)?;
    let summary = model.simulation_record(speed, preset, &opt, &sim);
    let s = &sim.summary;
    if let Some(dir) = &a.out {
        write_outputs(dir, &sim, &summary)?;
    }
    crate::output::check(&summary)?;
    if a.common.json {
        return print_json(&summary);
    }
    outln!(
        "Simulation: U = {speed:.4} m/s (U/(b w_t) = {:.4}), preset {preset} deg, {} aerodynamics, dt = {} s, {} s",
        speed / model.b_omega_pitch(),
        model.aero_kind().as_str(),
        opt.dt,
        opt.duration
    );
    if s.response.as_str() == "diverging" {
        outln!(
            "  stopped at t = {:.4} s: the response diverges",
            sim.steps as f64 * opt.dt
        );
    }
    outln!(
        "  settled window {:.2}-{:.2} s, {} cycles",
        s.window_s[0],
        s.window_s[1],
        s.cycles
    );
    outln!("  response           {}", s.response.as_str());
    match s.response.as_str() {
        "too-short" => outln!(
            "  warning: fewer than {} cycles in the settled window: no class and no frequency; \
             run longer (--duration)",
            stallflutter::response::MIN_CYCLES
        ),
        "growing" | "settling" => outln!(
            "  note: the envelope has not settled by the end of the run; run longer (--duration)"
        ),
        _ => {}
    }
    outln!(
        "  pitch  (deg)       mean {:>9.4}   peak-to-peak {:>9.4}   [{:.4}, {:.4}]",
        s.pitch_mean_deg,
        s.pitch_pp_deg,
        s.pitch_min_deg,
        s.pitch_max_deg
    );
    outln!(
        "  plunge (mm)        mean {:>9.4}   peak-to-peak {:>9.4}   [{:.4}, {:.4}]",
        s.plunge_mean_mm,
        s.plunge_pp_mm,
        s.plunge_min_mm,
        s.plunge_max_mm
    );
    match s.frequency_hz {
        Some(f) => outln!("  frequency (Hz)     {f:.4}"),
        None => outln!("  frequency (Hz)     -"),
    }
    if let Some(g) = s.growth_rate_per_s {
        outln!("  growth rate (1/s)  {g:.5}");
    }
    if let Some(dir) = &a.out {
        outln!(
            "  wrote {}/timeseries.csv, timeseries.svg, timeseries.png and summary.json",
            dir.display()
        );
    }
    Ok(())
}

fn write_outputs(dir: &Path, sim: &Simulation, summary: &SimulationRecord) -> Result<()> {
    create_dir(dir)?;
    let ts = &sim.series;
    let cols = ts.columns();
    let mut header: Vec<&str> = cols.iter().map(|c| c.0).collect();
    header.push("flow_phase");
    let mut rows = Vec::with_capacity(ts.len());
    for i in 0..ts.len() {
        let mut rec = Vec::with_capacity(header.len());
        for (name, col) in &cols {
            let v = col[i];
            if !v.is_finite() {
                anyhow::bail!("non-finite {name} at t = {} s; not written", ts.t[i]);
            }
            rec.push(format!("{v:.10e}"));
        }
        rec.push(FlowPhase::from_code(ts.phase[i]).as_str().to_string());
        rows.push(rec);
    }
    write_csv(&dir.join("timeseries.csv"), &header, &rows)?;
    let label = format!(
        ", U = {} m/s, preset {} deg",
        summary.speed_m_s, summary.preset_deg
    );
    plots::save_sized(
        &dir.join("timeseries"),
        &history::history_panels(ts, &label),
        1,
        (900, 250),
    )?;
    write_json(&dir.join("summary.json"), summary)
}

fn stability(a: StabilityArgs) -> Result<()> {
    let model = model(&a.common)?;
    let preset = check_preset(a.preset.unwrap_or(model.case().structure.preset_deg))?;
    if let Some((lo, hi, step)) = a.speeds {
        let rec = model.stability_sweep(&speed_range(lo, hi, step), preset)?;
        return vg_cmd::report(&rec, a.out.as_deref(), a.common.json);
    }
    if a.out.is_some() {
        return Err(user(
            "--out writes the V-g diagram: it needs --speeds A:B:STEP",
        ));
    }
    let speed = airspeed(&model, a.speed, a.reduced_velocity)?;
    let st = model.stability(speed, preset)?;
    crate::output::check(&st)?;
    if a.common.json {
        return print_json(&st);
    }
    outln!(
        "Equilibrium at U = {speed:.4} m/s, preset {preset} deg ({}): alpha = {:.4} deg, pitch = {:.4} deg, plunge hb = {:.6}",
        model.aero_kind().as_str(),
        st.alpha_deg,
        st.pitch_deg,
        st.plunge_hb
    );
    for n in &st.nonsmooth {
        outln!("  note: {n}");
    }
    outln!(
        "{:>14}  {:>14}  {:>10}  {:>12}  {:>10}",
        "Re (1/s)",
        "Im (rad/s)",
        "f (Hz)",
        "f_n (Hz)",
        "zeta"
    );
    for m in &st.modes {
        outln!(
            "{:>14.5}  {:>14.5}  {:>10.4}  {:>12.4}  {:>10.5}",
            m.real,
            m.imag,
            m.frequency_hz,
            m.natural_frequency_hz,
            m.damping_ratio
        );
    }
    outln!(
        "real eigenvalues (1/s): {}",
        st.real_eigenvalues
            .iter()
            .map(|r| format!("{r:.4e}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    Ok(())
}

fn sweep_cmd(a: SweepArgs) -> Result<()> {
    let model = model(&a.common)?;
    let (lo, hi, step) = match (a.speeds, a.reduced_velocities) {
        (Some(r), _) => r,
        (None, Some((v0, v1, dv))) => {
            let u = |v: f64| model.speed_from_reduced_velocity(v);
            (u(v0), u(v1), u(dv))
        }
        (None, None) => return Err(user("give --speeds or --reduced-velocities")),
    };
    let presets = if a.presets.is_empty() {
        vec![model.case().structure.preset_deg]
    } else {
        a.presets.clone()
    };
    for &p in &presets {
        check_preset(p)?;
    }
    let opt = SweepOptions {
        speeds: speed_range(lo, hi, step),
        presets: presets.clone(),
        branches: a.branches.clone(),
        sim: model.run_options(a.duration, None)?,
    };
    model.check_sweep(&opt)?;
    let n = (opt.speeds.len() * presets.len() * a.branches.len()) as u64;
    let pb = reproduce::progress(n, "sweep", std::io::stderr().is_terminal());
    let record = model.sweep_record(&opt, &|| pb.inc(1))?;
    pb.finish_and_clear();
    let rows = &record.points;
    if let Some(dir) = &a.out {
        create_dir(dir)?;
        reproduce::write_bifurcation_csv(&dir.join("bifurcation.csv"), rows)?;
        let mut panels = Vec::new();
        for &p in &presets {
            panels.extend(reproduce::bifurcation_panels(
                rows,
                p,
                &format!(" ({})", model.aero_kind().as_str()),
            ));
        }
        plots::save(&dir.join("bifurcation"), &panels, 2)?;
    }
    crate::output::check(&record)?;
    if a.common.json {
        return print_json(&record);
    }
    outln!(
        "{:>8} {:>8} {:>6} {:>10} {:>10} {:>11} {:>11} {:>8}  response",
        "preset",
        "U (m/s)",
        "branch",
        "pitch max",
        "pitch min",
        "plunge max",
        "plunge min",
        "f (Hz)"
    );
    for p in rows {
        outln!(
            "{:>8.2} {:>8.3} {:>6} {:>10.3} {:>10.3} {:>11.3} {:>11.3} {:>8}  {}",
            p.preset_deg,
            p.speed_m_s,
            p.branch.as_str(),
            p.pitch_max_deg,
            p.pitch_min_deg,
            p.plunge_max_mm,
            p.plunge_min_mm,
            p.frequency_hz
                .map(|f| format!("{f:.3}"))
                .unwrap_or("-".into()),
            p.response.as_str()
        );
    }
    if let Some(dir) = &a.out {
        outln!(
            "wrote {}/bifurcation.csv, bifurcation.svg, bifurcation.png",
            dir.display()
        );
    }
    Ok(())
}

fn reproduce_cmd(a: ReproduceArgs) -> Result<()> {
    let case = load_case(a.case.as_deref())?;
    let source = match &a.case {
        Some(p) => format!("case file {}", p.display()),
        None => "the embedded case, `stallflutter case show`".to_string(),
    };
    let model = Model::new(&case)?;
    let settings = Settings {
        speed_step_m_s: a.speed_step,
        duration_s: a.duration,
        continuation: !a.no_continuation,
        ..Settings::default()
    };
    settings.validate()?;
    let bars = reproduce::Bars::new(std::io::stderr().is_terminal());
    let t0 = std::time::Instant::now();
    if a.readings {
        let study = stallflutter::paper::readings(&case, &settings, &bars)?;
        bars.finish();
        reproduce::write_readings(&a.out, &study)?;
        crate::output::check(&study)?;
        if a.json {
            return print_json(&study);
        }
        outln!(
            "Readings study of {} ({} readings) in {:.1} s; wrote {}/readings.csv",
            source,
            study.rows.len(),
            t0.elapsed().as_secs_f64(),
            a.out.display()
        );
        outln!(
            "{:>10} {:>11} {:>17} {:>14} {:>10} {:>8} {:>7}  agree",
            "A1",
            "A2",
            "A3",
            "A8",
            "U_F (m/s)",
            "f_F (Hz)",
            "Uc/Uc0"
        );
        for (i, r) in study.rows.iter().enumerate() {
            let f = |v: Option<f64>, d: usize| {
                v.map(|x| format!("{x:.d$}")).unwrap_or_else(|| "-".into())
            };
            outln!(
                "{:>10} {:>11} {:>17} {:>14} {:>10} {:>8} {:>7}  {}/{}{}",
                stallflutter::paper::serde_name(&r.plunge_length),
                stallflutter::paper::serde_name(&r.plunge_stiffness),
                stallflutter::paper::serde_name(&r.damping),
                r.pitch_spring_reference.as_str(),
                f(r.linear_flutter_speed_m_s, 3),
                f(r.linear_flutter_frequency_hz, 3),
                f(r.fig16_max_ratio, 3),
                r.agreeing,
                r.total,
                if i == study.best { "  <- best" } else { "" }
            );
        }
        return Ok(());
    }
    let rep = model.reproduce(&settings, &bars)?;
    bars.finish();
    reproduce::write_reproduction(&a.out, &rep, &source)?;
    let summary = &rep.summary;
    crate::output::check(&summary)?;
    if a.json {
        return print_json(&summary);
    }
    outln!(
        "Reproduced dos Santos et al. (2017) on {} ({}) in {:.1} s; wrote {}/report.html",
        summary.case.name,
        source,
        t0.elapsed().as_secs_f64(),
        a.out.display()
    );
    outln!(
        "  {} of {} statements of the paper agree",
        summary.agreeing,
        summary.total
    );
    for c in &summary.paper_checks {
        outln!(
            "  [{}] {} -- measured: {}",
            if c.agrees { "agrees  " } else { "DIFFERS " },
            c.statement,
            c.measured
        );
    }
    Ok(())
}
