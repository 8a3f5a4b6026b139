"""stallflutter: nonlinear aeroelastic analysis of airfoil sections, in Python.

A 2-DOF pitch-plunge typical section with nonlinear springs and a preset incidence, coupled to
the 12-state Beddoes-Leishman dynamic-stall model (dos Santos, Pereira & Marques 2017,
J. Fluids Struct. 74, 19-34): time simulation, static equilibrium, eigenvalue stability and
flutter speed. The engine is the Rust library `stallflutter`; this package is a thin binding
over it, and its results are identical to the command-line tool's `--json` output.

Example:

    >>> import stallflutter as sf
    >>> case = sf.Case.default()
    >>> round(case.flutter()["flutter_speed_m_s"], 3)
    13.358
    >>> sim = case.simulate(15.5, duration_s=4.0)
    >>> sim.pitch_deg.shape, sim.summary["response"]
    ((4001,), 'growing')

Errors are `ValueError` subclasses: `CaseError` (bad case), `ArgumentError` (bad argument)
and `NumericalError` (a numerical procedure failed), all derived from `StallflutterError`.
A missing case file raises `FileNotFoundError`.
"""

from ._native import (
    DOS_SANTOS_2017_TOML,
    SERIES_FIELDS,
    ArgumentError,
    Case,
    CaseError,
    NumericalError,
    Simulation,
    StallflutterError,
    __version__,
)

# Planned entry points (see issue 5): `Case.sweep(speeds, presets, aero="bl")` and the
# prescribed-motion driver `pitching(...)` are added here once the library provides them.

__all__ = [
    "Case",
    "Simulation",
    "StallflutterError",
    "CaseError",
    "ArgumentError",
    "NumericalError",
    "DOS_SANTOS_2017_TOML",
    "SERIES_FIELDS",
    "__version__",
]
