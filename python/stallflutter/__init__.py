"""stallflutter: nonlinear aeroelastic analysis of airfoil sections, in Python.

A 2-DOF pitch-plunge typical section with nonlinear springs and a preset incidence, coupled to
the 12-state Beddoes-Leishman dynamic-stall model (dos Santos, Pereira & Marques 2017,
J. Fluids Struct. 74, 19-34): time simulation, static equilibrium, eigenvalue stability,
flutter speed and bifurcation sweeps over airspeed; the aerodynamic models alone under a
prescribed pitching motion, compared with measured loops (NASA TM-84245); and the paper's
reproduction with its checks (`reproduce`) and the study of its readings (`readings`). The
engine is the Rust library `stallflutter`; this package is a thin binding over it, and its
results are identical to the command-line tool's `--json` output.

Example:

    >>> import stallflutter as sf
    >>> case = sf.Case.default()
    >>> result = case.flutter()
    >>> result["status"], 10.0 < result["flutter_speed_m_s"] < 20.0
    ('flutter', True)
    >>> sim = case.simulate(15.5, duration_s=4.0)
    >>> sim.pitch_deg.shape, sim.pitch_deg.dtype.name
    ((4001,), 'float64')
    >>> diagram = case.sweep([12.0, 14.0, 16.0], presets=[0.0], duration_s=6.0)
    >>> [(p["branch"], p["speed_m_s"]) for p in diagram["points"]][:3]
    [('up', 12.0), ('up', 14.0), ('up', 16.0)]
    >>> cols = case.sweep_arrays([12.0, 14.0, 16.0], branches="fresh", duration_s=6.0)
    >>> cols["pitch_pp_deg"].shape
    (3,)
    >>> loop = sf.pitching(0.3, 0.1, 10.0, 5.0)     # NACA 0012, M = 0.3: the CLI's default
    >>> loop.summary["converged"], loop.cl.shape == loop.phase_deg.shape
    (True, True)

Errors are `ValueError` subclasses: `CaseError` (bad case), `ArgumentError` (bad argument)
and `NumericalError` (a numerical procedure failed), all derived from `StallflutterError`.
A missing case file or `compare` file raises `FileNotFoundError`.

Aerodynamic models (`aero=`): "bl", "bl-attached", "wagner", "quasi-steady" (time domain:
every analysis) and "theodorsen" (frequency domain: `Case.flutter` only).
"""

from ._native import (
    DOS_SANTOS_2017_TOML,
    NACA0012_M03_TOML,
    PAPER_CHECK_IDS,
    PITCHING_FIELDS,
    SERIES_FIELDS,
    SWEEP_FIELDS,
    ArgumentError,
    Case,
    CaseError,
    NumericalError,
    Pitching,
    Reproduction,
    Simulation,
    StallflutterError,
    __version__,
    pitching,
    readings,
    reproduce,
)

__all__ = [
    "Case",
    "Simulation",
    "Pitching",
    "Reproduction",
    "pitching",
    "reproduce",
    "readings",
    "StallflutterError",
    "CaseError",
    "ArgumentError",
    "NumericalError",
    "DOS_SANTOS_2017_TOML",
    "NACA0012_M03_TOML",
    "SERIES_FIELDS",
    "SWEEP_FIELDS",
    "PITCHING_FIELDS",
    "PAPER_CHECK_IDS",
    "__version__",
]
