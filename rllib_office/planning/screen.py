"""Model-screened exploration: which of a day's exploratory candidates may be deployed.

Each real day of an exploring iteration, the controller's exploration policy draws
`candidates` actions; the online ensemble (`planning.ensemble.PlanningEnsemble`) predicts each
one's bill beside TOU's, member by member. With D_k = (member k's bill of the candidate) -
(member k's bill of TOU's points), a candidate passes when

    mean_k D_k + kappa * sd_k D_k <= 0

(pessimistic: it must beat TOU by kappa members' sd under the model's own bias, which the
difference cancels). The first passing candidate in the order drawn is deployed (the exploration
policy's draw, conditioned on passing); if none passes, the deterministic policy's action if it
passes, else TOU's points. A candidate that fails is never deployed. Pure numpy.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

DEPLOYED_CANDIDATE, DEPLOYED_DETERMINISTIC, DEPLOYED_TOU = "candidate", "deterministic", "tou"


@dataclass(frozen=True)
class ScreenRule:
    candidates: int  # exploratory actions drawn per real day
    kappa: float  # members' sd the margin over TOU must exceed

    def __post_init__(self) -> None:
        if self.candidates < 1 or self.kappa < 0:
            raise ValueError(f"need candidates >= 1 and kappa >= 0 (got {self.candidates}, {self.kappa})")

    def bounds(self, costs: np.ndarray, tou_costs: np.ndarray) -> np.ndarray:
        """Pessimistic bound of each candidate's saving against TOU: costs (K, C), tou_costs (K,)
        -> mean_k D + kappa sd_k D (C,); a candidate passes where it is <= 0."""
        d = np.asarray(costs, np.float64) - np.asarray(tou_costs, np.float64)[:, None]
        return d.mean(axis=0) + self.kappa * d.std(axis=0)

    def choose(self, candidate_bounds: np.ndarray, deterministic_bound: float) -> tuple[str, int]:
        """What to deploy: (candidate, its index) for the first passing one, else (deterministic, -1)
        if the deterministic action passes, else (tou, -1)."""
        passing = np.flatnonzero(np.asarray(candidate_bounds) <= 0)
        if len(passing):
            return DEPLOYED_CANDIDATE, int(passing[0])
        if deterministic_bound <= 0:
            return DEPLOYED_DETERMINISTIC, -1
        return DEPLOYED_TOU, -1
