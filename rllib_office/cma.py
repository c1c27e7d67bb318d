"""The `cmaes` package, imported without scipy.stats.

Its CMA (the model-predictive planner's, `planning.model_predictive`) is numpy alone, but the
package's `__init__` also imports its margin variants (CMAwM, CatCMAwM), which take two functions
from scipy.stats where scipy is installed and cmaes's own (`cmaes._stats`) where it is not.
Importing scipy.stats is over a second of CPU, most of what a cold `rllib-office advise` of a
model-predictive state spends beyond torch. The suite runs no margin variant, so the package is
imported with scipy.stats hidden: the same CMA, bit for bit; a margin variant would compute its
two functions with cmaes's fallback. Where scipy.stats is loaded already, nothing is hidden.
"""

from __future__ import annotations

import importlib
import sys
from types import ModuleType


def import_cmaes() -> ModuleType:
    """The `cmaes` module (see the module doc)."""
    if "cmaes" in sys.modules or "scipy.stats" in sys.modules:
        return importlib.import_module("cmaes")
    sys.modules["scipy.stats"] = None  # type: ignore[assignment]  # `from scipy import stats` raises ImportError
    try:
        return importlib.import_module("cmaes")
    finally:
        del sys.modules["scipy.stats"]
