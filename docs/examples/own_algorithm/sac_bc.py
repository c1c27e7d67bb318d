"""A worked example of bringing your own RLlib algorithm: SAC+BC (SAC's actor loss plus a
behaviour-cloning term, weight `bc_weight`), on the suite's protocol.

Three parts, each a thin subclass of the suite's SAC (rllib_office.rl.sac) or its learner:
the config (a new field, its learner), the Algorithm (its config), the learner (the loss). Then
one `register_algorithm` call makes `algorithm: sac_bc` valid in SAC-protocol experiments, with
`algorithm_options: {bc_weight: ...}` checked by `SACBCOptions` before Ray starts.

Install it as an entry point of the group `rllib_office.algorithms`, so every process that
builds the algorithm (Tune's trials run in Ray workers) finds it by name:

    [project.entry-points."rllib_office.algorithms"]
    sac_bc = "sac_bc"          # the module below, importable where the suite runs

docs/offline_algorithms.md runs it; tests/test_offline_algorithms.py runs this file as it is.
"""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict, Field
from ray.rllib.algorithms.algorithm_config import NotProvided
from ray.rllib.core.columns import Columns
from ray.rllib.core.learner.learner import POLICY_LOSS_KEY

from rllib_office.rl.algorithm_registry import register_algorithm
from rllib_office.rl.learner import OfficeSACTorchLearner
from rllib_office.rl.sac import OfficeSAC, OfficeSACConfig


class SACBCTorchLearner(OfficeSACTorchLearner):
    """SAC's loss; the actor's also pulls its deterministic action toward the batch's actions."""

    def compute_loss_for_module(self, *, module_id: str, config: Any, batch: dict, fwd_out: dict) -> Any:
        total = super().compute_loss_for_module(module_id=module_id, config=config, batch=batch, fwd_out=fwd_out)
        dist = self.module[module_id].get_train_action_dist_cls().from_logits(fwd_out[Columns.ACTION_DIST_INPUTS])
        bc = ((dist.to_deterministic().sample() - batch[Columns.ACTIONS]) ** 2).sum(-1).mean()
        key = (module_id, POLICY_LOSS_KEY)  # the actor's loss, which its optimizer steps on
        self._temp_losses[key] = self._temp_losses[key] + config.bc_weight * bc
        self.metrics.log_value((module_id, "bc_loss"), bc, window=1)
        return total + config.bc_weight * bc


class SACBCConfig(OfficeSACConfig):
    def __init__(self, algo_class: type | None = None) -> None:
        super().__init__(algo_class=algo_class or SACBC)
        self.bc_weight = 1.0

    def training(self, *, bc_weight: float = NotProvided, **kwargs: Any) -> SACBCConfig:
        super().training(**kwargs)
        if bc_weight is not NotProvided:
            self.bc_weight = bc_weight
        return self

    def get_default_learner_class(self) -> type:
        return SACBCTorchLearner


class SACBC(OfficeSAC):
    @classmethod
    def get_default_config(cls) -> SACBCConfig:
        return SACBCConfig()


class SACBCOptions(BaseModel):
    """`algorithm_options` of `algorithm: sac_bc`."""

    model_config = ConfigDict(extra="forbid")
    bc_weight: float = Field(ge=0, allow_inf_nan=False, description="weight of the behaviour-cloning term")


# SAC's fields and networks: it starts from a SAC (or CQL) pretraining and SAC can start from it.
register_algorithm("sac_bc", SACBCConfig, family="sac", networks="sac", options=SACBCOptions, replace=True)
