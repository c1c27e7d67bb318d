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


@dataclass(frozen=True)
class ReverseSchedule:
    """Reverse DAgger's ratio: planning days per real day rise as the ensemble's tracked error falls.

    With e the tracked error (the online ensemble's mean absolute error of a day's bill, $/day,
    on its newest real days before they entered its fit), the ratio is the linear ramp

        M(e) = max_ratio * clip((error_high - e) / (error_high - error_low), 0, 1)

    0 at or above `error_high`, `max_ratio` at or below `error_low`; before any error is
    tracked (no ensemble yet, or none scored), M = 0: real days only. An iteration of T real
    days adds floor(M(e) T) planning days. A pure function of e: a checkpoint that keeps the
    error records resumes the schedule exactly, and a worse error lowers the ratio again.
    """

    max_ratio: float
    error_high: float  # $/day: at or above, no planning days
    error_low: float  # $/day: at or below, max_ratio planning days per real day

    def __post_init__(self) -> None:
        if self.max_ratio < 0 or not 0 <= self.error_low < self.error_high:
            raise ValueError(
                f"need max_ratio >= 0 and 0 <= error_low < error_high (got {self.max_ratio}, "
                f"{self.error_low}, {self.error_high})"
            )

    def ratio(self, error: float | None) -> float:
        """M(e); 0 while no error is tracked."""
        if error is None:
            return 0.0
        trust = (self.error_high - error) / (self.error_high - self.error_low)
        return self.max_ratio * min(1.0, max(0.0, trust))

    def planning_days(self, error: float | None, real_days: int) -> int:
        """floor(M(e) T) planning days for T real days."""
        return math.floor(self.ratio(error) * real_days + _ROUNDING)
