"""stallflutter: nonlinear aeroelastic analysis of airfoil sections (type stubs)."""

from ._native import DOS_SANTOS_2017_TOML as DOS_SANTOS_2017_TOML
from ._native import SERIES_FIELDS as SERIES_FIELDS
from ._native import SWEEP_FIELDS as SWEEP_FIELDS
from ._native import ArgumentError as ArgumentError
from ._native import Case as Case
from ._native import CaseError as CaseError
from ._native import NumericalError as NumericalError
from ._native import Simulation as Simulation
from ._native import StallflutterError as StallflutterError
from ._native import __version__ as __version__

__all__ = [
    "Case",
    "Simulation",
    "StallflutterError",
    "CaseError",
    "ArgumentError",
    "NumericalError",
    "DOS_SANTOS_2017_TOML",
    "SERIES_FIELDS",
    "SWEEP_FIELDS",
    "__version__",
]
