//! Work budgets, checked before any numerics: the one place that validates a run's duration
//! and time step and bounds the work of a command (the CLI and the Python bindings both call
//! these through [`crate::Model`]).
//!
//! A time step of the default 16-state system costs about 0.5 µs, so [`MAX_STEPS_PER_RUN`]
//! (1e7 steps) is 5-10 s of CPU for one simulation and [`MAX_STEPS_PER_COMMAND`]
//! (1e9 steps) about 10 minutes of CPU for a whole sweep or reproduction.

use crate::error::num;
use crate::integrate::SimOptions;
use crate::{Error, Result};

/// Largest number of time steps of one simulation.
pub const MAX_STEPS_PER_RUN: f64 = 1e7;

/// Largest total number of time steps of one command (a sweep, a reproduction, the readings
/// study).
pub const MAX_STEPS_PER_COMMAND: f64 = 1e9;

/// `base` with the duration and time step replaced where given, validated: both finite and
/// `> 0`, `dt <= duration`, at most [`MAX_STEPS_PER_RUN`] steps. Errors name `duration` or
/// `dt` (exit code 2 in the CLI, `ArgumentError` in Python); a duration shorter than the step
/// names the value that was given (`duration` if only it was).
pub fn run_options(base: SimOptions, duration: Option<f64>, dt: Option<f64>) -> Result<SimOptions> {
    let mut opt = base;
    if let Some(d) = duration {
        opt.duration = d;
    }
    if let Some(h) = dt {
        opt.dt = h;
    }
    if let Some(d) = duration {
        crate::bounds::check("duration", d)?;
    }
    if let Some(h) = dt {
        crate::bounds::check("dt", h)?;
    }
    match check_run(&opt) {
        Err(Error::Invalid { field, reason }) if field == "dt" && dt.is_none() => {
            Err(Error::Invalid {
                field: "duration".into(),
                reason,
            })
        }
        Err(Error::Budget { field, reason }) if field != "duration" && dt.is_none() => {
            Err(Error::Budget {
                field: "duration".into(),
                reason,
            })
        }
        r => r.map(|_| opt),
    }
}

/// Check the duration and time step of one run (see [`run_options`]).
pub fn check_run(opt: &SimOptions) -> Result<()> {
    if !(opt.duration.is_finite() && opt.duration > 0.0) {
        return Err(Error::invalid(
            "duration",
            format!("must be a finite number > 0 s, got {}", num(opt.duration)),
        ));
    }
    if !(opt.dt.is_finite() && opt.dt > 0.0) {
        return Err(Error::invalid(
            "dt",
            format!("must be a finite number > 0 s, got {}", num(opt.dt)),
        ));
    }
    if opt.dt > opt.duration {
        return Err(Error::invalid(
            "dt",
            format!(
                "the time step ({} s) must not exceed the duration ({} s)",
                num(opt.dt),
                num(opt.duration)
            ),
        ));
    }
    if !(opt.sample_dt.is_finite() && opt.sample_dt > 0.0) {
        return Err(Error::invalid(
            "sample_dt",
            format!("must be a finite number > 0 s, got {}", num(opt.sample_dt)),
        ));
    }
    if opt.duration / opt.dt > MAX_STEPS_PER_RUN {
        return Err(Error::budget(
            "duration",
            format!(
                "{} s at dt = {} s is more than {MAX_STEPS_PER_RUN:e} steps per run; \
                 shorten the duration or increase dt",
                num(opt.duration),
                num(opt.dt)
            ),
        ));
    }
    if opt.duration / opt.sample_dt > MAX_STEPS_PER_RUN {
        return Err(Error::budget(
            "duration",
            format!(
                "{} s at sample_dt = {} s is more than {MAX_STEPS_PER_RUN:e} samples per run; \
                 shorten the duration or raise simulation.sample_dt_s",
                num(opt.duration),
                num(opt.sample_dt)
            ),
        ));
    }
    Ok(())
}

/// Check the total work of a command of `runs` simulations of `opt` each: at most
/// [`MAX_STEPS_PER_COMMAND`] steps. `what` names the command in the message.
pub fn check_command(what: &str, runs: usize, opt: &SimOptions) -> Result<()> {
    check_run(opt)?;
    let steps = runs as f64 * opt.duration / opt.dt;
    if steps > MAX_STEPS_PER_COMMAND {
        return Err(Error::budget(
            "duration",
            format!(
                "{what}: {runs} runs of {} s at dt = {} s are {steps:.3e} time steps, more than \
                 the budget of {MAX_STEPS_PER_COMMAND:e}; use fewer airspeeds or presets, or a \
                 shorter duration",
                num(opt.duration),
                num(opt.dt)
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_durations_and_steps_name_the_field() {
        let base = SimOptions::default();
        for (d, h, field) in [
            (Some(0.0), None, "duration"),
            (Some(f64::NAN), None, "duration"),
            (None, Some(-1e-3), "dt"),
            (Some(1.0), Some(2.0), "dt"),
            (Some(1e-4), None, "duration"),
            (Some(1e6), Some(1e-3), "duration"),
        ] {
            let e = run_options(base, d, h).unwrap_err().to_string();
            assert!(e.contains(&format!("`{field}`")), "{d:?} {h:?}: {e}");
        }
        let ok = run_options(base, Some(3.0), Some(2e-3)).unwrap();
        assert_eq!((ok.duration, ok.dt), (3.0, 2e-3));
        assert!(check_command("sweep", 1000, &ok).is_ok());
        assert!(check_command("sweep", 100_000_000, &ok).is_err());
    }
}
