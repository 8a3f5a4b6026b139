#!/usr/bin/env python3
"""Speed of stallflutter's prescribed-pitching driver against welib's dynamic-stall model on
the same task: 20 s of simulated time of a NACA 0012 section pitching as
alpha = 12 + 10 sin(omega t) deg at k = omega b / U = 0.1, M = 0.3 (U = 102 m/s, c = 0.61 m),
the loads of the last two cycles at 360 samples per cycle.

* stallflutter: `stallflutter pitching --mach 0.3 --k 0.1 --mean 12 --amplitude 10
  --duration 20 --json` (12-state Beddoes-Leishman, exponential stepper with located
  switches, automatic step). Net time = median CPU time of the process minus the median CPU
  time of the same process running one cycle (start-up: exec, case parsing).
* welib (E. Branlard, https://github.com/ebranlard/welib): `welib.airfoils.DynamicStall`,
  the 4-state Hansen-Gaunaa-Madsen (MHH/HGM) model, on a static polar with the same Kirchhoff
  separation law as the BL case (Table 2 constants), timed two ways (net time = median of
  in-process CPU times, `time.process_time`; the Python import is excluded):
  - API: `dynstall_mhh_sim(time, u, p)`, welib's documented entry point (scipy `solve_ivp`,
    RK45 at default tolerances, then a pandas DataFrame of the outputs), with `time` = 0 and
    the output samples, so it integrates the same 20 s and returns the same samples;
  - core: the same `solve_ivp` call on `dynstall_mhh_dxdt` and `dynstall_mhh_outputs` at the
    samples, without the DataFrame: a lower bound on welib's time that no welib user gets
    from its API.

All times are CPU times (user + system), not wall times, so that a loaded machine inflates
them less (both programs are single-threaded).

The ratios are welib / stallflutter on the net times, for both welib timings. The models
differ (4 vs 12 states); the task and its outputs are the same.

Usage (from the repository root, after `cargo build --release`):

    python3 -m venv /tmp/welib-venv
    /tmp/welib-venv/bin/pip install welib     # see below if the build fails
    /tmp/welib-venv/bin/python scripts/bench-vs-welib.py [--repeat 5]

welib 4.2.1's source distribution lacks its `requirements.txt`, so `pip install welib` fails
with "No such file or directory: .../requirements.txt". Work-around: download the sdist,
unpack it, write `numpy scipy pandas matplotlib` (one a line) to `requirements.txt` in the
unpacked folder and `pip install` that folder. Exit code 2 if welib cannot be imported or the
stallflutter binary is missing.
"""
import argparse
import json
import math
import os
import resource
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "target", "release", "stallflutter")

MACH, K, MEAN, AMP, CHORD, SOUND = 0.3, 0.1, 12.0, 10.0, 0.61, 340.0
DURATION, SAMPLES = 20.0, 360


def child_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def run_ours(args):
    """CPU time (user + system) of one stallflutter process, and its JSON output."""
    c0 = child_cpu()
    out = subprocess.run(
        [BIN, "pitching", "--mach", str(MACH), "--k", str(K), "--mean", str(MEAN),
         "--amplitude", str(AMP), "--json"] + args,
        check=True, capture_output=True, text=True,
    )
    return child_cpu() - c0, json.loads(out.stdout)


def static_polar(np):
    """NACA 0012 static polar from the Kirchhoff law of the BL case (Table 2), deg grid."""
    cn_alpha, a1, s1, s2, k0, k1, k2, eta = 6.188, 15.25, 3.0, 2.3, 0.0025, -0.135, 0.04, 0.965
    alpha = np.linspace(-30.0, 30.0, 241)

    def f_of(a):
        a = abs(a)
        return 1 - 0.3 * math.exp((a - a1) / s1) if a <= a1 else 0.04 + 0.66 * math.exp((a1 - a) / s2)

    cl, cd, cm = [], [], []
    for a in alpha:
        r = math.radians(a)
        f = f_of(a)
        cn = cn_alpha * ((1 + math.sqrt(f)) / 2) ** 2 * r
        ct = eta * cn_alpha * math.sqrt(f) * r * r
        cl.append(cn * math.cos(r) + ct * math.sin(r))
        cd.append(cn * math.sin(r) - ct * math.cos(r) + 0.008)
        cm.append((k0 + k1 * (1 - f) + k2 * math.sin(math.pi * f * f)) * cn_alpha * r)
    return alpha, np.array(cl), np.array(cd), np.array(cm)


def run_welib(np, ds, polar_cls):
    alpha_deg, cl, cd, cm = static_polar(np)
    polar = polar_cls(alpha=np.radians(alpha_deg), cl=cl, cd=cd, cm=cm, radians=True,
                      compute_params=True)
    p = ds.dynstall_mhh_param_from_polar(polar, CHORD, constants="OpenFAST")
    U = MACH * SOUND
    omega = 2 * K * U / CHORD
    th0, th1 = math.radians(MEAN), math.radians(AMP)
    u = {
        "U": lambda t: U,
        "U_dot": lambda t: 0.0,
        "alpha": lambda t: th0 + th1 * math.sin(omega * t),
        "omega": lambda t: th1 * omega * math.cos(omega * t),
    }
    u["alpha_34"] = u["alpha"]
    period = 2 * math.pi / omega
    cycles = math.floor(DURATION / period)
    # Output samples: the last two whole cycles, SAMPLES per cycle (as ours).
    t_out = np.array([(cycles - 2) * period + j * period / SAMPLES for j in range(2 * SAMPLES + 1)])
    from scipy.integrate import solve_ivp

    x0 = ds.dynstall_mhh_steady(0, u, p)
    t0 = time.process_time()
    sol = solve_ivp(lambda t, x: ds.dynstall_mhh_dxdt(t, x, u, p), t_span=[0.0, DURATION],
                    y0=x0, t_eval=t_out)
    cl_out = [ds.dynstall_mhh_outputs(t, sol.y[:, i], u, p)[0] for i, t in enumerate(t_out)]
    core = time.process_time() - t0
    # The API: the same integration (t_span from 0, t_eval = the samples) and outputs.
    t0 = time.process_time()
    df = ds.dynstall_mhh_sim(np.concatenate([[0.0], t_out]), u, p)
    api = time.process_time() - t0
    cl_api = float(df["Cl_[-]"].to_numpy()[1:].max())
    if abs(cl_api - max(cl_out)) > 1e-9:
        raise SystemExit(f"welib API and core disagree: Cl_max {cl_api} vs {max(cl_out)}")
    return core, api, sol.nfev, max(cl_out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args()
    if not os.path.exists(BIN):
        print(f"missing {BIN}: run `cargo build --release` first", file=sys.stderr)
        return 2
    try:
        import numpy as np
        from welib.airfoils import DynamicStall as ds
        from welib.airfoils.Polar import Polar
    except ImportError as e:
        print(f"welib is not installed ({e}); see the header of this script", file=sys.stderr)
        return 2
    np.seterr(all="ignore")

    ours = [run_ours(["--duration", str(DURATION)]) for _ in range(a.repeat)]
    start = [run_ours(["--cycles", "1"])[0] for _ in range(a.repeat)]
    t_ours = statistics.median(t for t, _ in ours)
    t_start = statistics.median(start)
    net_ours = max(t_ours - t_start, 1e-6)
    rec = ours[0][1]
    print(f"stallflutter: {rec['cycles']} cycles, {rec['integration_steps_per_cycle']} steps per "
          f"cycle, Cl_max {rec['cl_max']:.4f}; process {1e3 * t_ours:.1f} ms, start-up "
          f"{1e3 * t_start:.1f} ms, net {1e3 * net_ours:.2f} ms (median of {a.repeat})")

    runs = [run_welib(np, ds, Polar) for _ in range(a.repeat)]
    core = statistics.median(r[0] for r in runs)
    api = statistics.median(r[1] for r in runs)
    print(f"welib MHH (solve_ivp RK45): {runs[0][2]} right-hand sides, Cl_max "
          f"{runs[0][3]:.4f}; API dynstall_mhh_sim net {1e3 * api:.1f} ms, core (solve_ivp and "
          f"output function only) net {1e3 * core:.1f} ms (medians of {a.repeat})")
    print(f"ratio welib / stallflutter (net): API {api / net_ours:.0f}x, "
          f"core {core / net_ours:.0f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
