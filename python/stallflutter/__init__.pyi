"""stallflutter: nonlinear aeroelastic analysis of airfoil sections (type stubs)."""

from ._native import DOS_SANTOS_2017_TOML as DOS_SANTOS_2017_TOML
from ._native import NACA0012_M03_TOML as NACA0012_M03_TOML
from ._native import PAPER_CHECK_IDS as PAPER_CHECK_IDS
from ._native import PITCHING_FIELDS as PITCHING_FIELDS
from ._native import SERIES_FIELDS as SERIES_FIELDS
from ._native import SWEEP_FIELDS as SWEEP_FIELDS
from ._native import ArgumentError as ArgumentError
from ._native import Case as Case
from ._native import CaseError as CaseError
from ._native import NumericalError as NumericalError
from ._native import Pitching as Pitching
from ._native import Reproduction as Reproduction
from ._native import Simulation as Simulation
from ._native import StallflutterError as StallflutterError
from ._native import __version__ as __version__
from ._native import pitching as pitching
from ._native import readings as readings
from ._native import reproduce as reproduce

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
