"""DAgger's mixing schedule (Alg. 1 in docs/method.md): planning days per real day, decaying.

Blending iteration i (from 1) samples T real days and floor(M_i) x T planning days, with
M_1 = `initial_ratio` and M_{i+1} = `decay` M_i, i.e. M_i = M_1 decay^(i-1). The schedule is
a pure function of i, so a checkpoint need only keep i to resume it exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

# floor() of a ratio that is an integer up to rounding (M_1 decay^0, or decay = 1) is that integer.
_ROUNDING = 1e-9


@dataclass(frozen=True)
class BlendSchedule:
    initial_ratio: float  # M_1
    decay: float  # beta

    def __post_init__(self) -> None:
        if self.initial_ratio < 0 or not 0 < self.decay <= 1:
            raise ValueError(f"need initial_ratio >= 0 and 0 < decay <= 1 (got {self.initial_ratio}, {self.decay})")

    def ratio(self, i: int) -> float:
        """M_i for blending iteration i >= 1."""
        if i < 1:
            raise ValueError(f"blending iterations count from 1 (got {i})")
        return self.initial_ratio * self.decay ** (i - 1)

    def planning_days(self, i: int, real_days: int) -> int:
        """floor(M_i) x T planning days for the T real days of blending iteration i."""
        return math.floor(self.ratio(i) + _ROUNDING) * real_days
