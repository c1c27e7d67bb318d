"""RLlib's CQL, TQC, IQL and MARWIL learners on the suite's batch path, and Cal-QL on RLlib's CQL.

Each is RLlib's learner with only what the suite's batch path needs (rllib_office.rl.protocol:
one `Learner.update` call hands the learner many minibatches of numpy columns, never episodes):

- CQL and TQC: SAC's learner parts (rllib_office.rl.learner.OfficeSACTorchLearner: the targets
  after every step, the Adam betas, the temperature in the checkpoint), with RLlib's own backward
  pass per optimizer (their losses share one graph in ways SAC's single pass does not assume).
- IQL: its targets after every step (RLlib's IQL updates them once per `update` call, which is
  once per minibatch in its own training step, and once per iteration on the batch path).
- MARWIL: the value target of a transition is its discounted return; RLlib's learner connector
  computes it from episodes (GAE with lambda 1), which the batch path does not build. The
  office's episodes are one day, so that return is the day's reward.
- Cal-QL (Nakamoto et al., 2023): RLlib's CQL loss with the regularizer's Q-values of the
  policy's actions clipped from below by a reference value, the return of the behaviour's
  episode; with one-day episodes that is the day's reward.
"""

from __future__ import annotations

from typing import Any

import torch
from ray.rllib.algorithms.cql.torch.cql_torch_learner import CQLTorchLearner
from ray.rllib.algorithms.cql.torch.default_cql_torch_rl_module import DefaultCQLTorchRLModule
from ray.rllib.algorithms.iql.torch.iql_torch_learner import IQLTorchLearner
from ray.rllib.algorithms.marwil.torch.marwil_torch_learner import MARWILTorchLearner
from ray.rllib.algorithms.tqc.torch.tqc_torch_learner import TQCTorchLearner
from ray.rllib.core.columns import Columns
from ray.rllib.core.learner.learner import Learner
from ray.rllib.utils.annotations import override

from rllib_office.rl.learner import OfficeSACTorchLearner, TargetsEveryStep
from rllib_office.rl.module import SACMLPTorchRLModule

# The CQL regularizer's Q-values of the policy's actions (RLlib's CQL module's keys): at the
# batch's states, and at its next states, for the critic and its twin.
POLICY_Q_KEYS = ("q_curr_repeat", "q_next_repeat", "q_twin_curr_repeat", "q_twin_next_repeat")


class CQLMLPTorchRLModule(SACMLPTorchRLModule, DefaultCQLTorchRLModule):
    """RLlib's CQL forward pass on the paper's SAC networks (rllib_office.rl.module), so a CQL
    pretraining's weights load into SAC and Cal-QL alike."""


class OfficeCQLTorchLearner(OfficeSACTorchLearner, CQLTorchLearner):
    """RLlib's CQL loss and backward passes; SAC's target, Adam and temperature handling."""

    single_backward = False


class CalQLTorchLearner(OfficeCQLTorchLearner):
    """Cal-QL: RLlib's CQL loss with the policy's Q-values in the regularizer clipped from below
    by the batch's reference values (`reference_values`: the rewards, one-day episodes)."""

    # False: RLlib's CQL loss unclipped (the test of the clip compares both ways).
    clip: bool = True

    @override(CQLTorchLearner)
    def compute_loss_for_module(self, *, module_id: str, config: Any, batch: dict[str, Any], fwd_out: dict[str, Any]):
        if self.clip:
            reference = reference_values(batch)
            fwd_out = dict(fwd_out)
            for key in POLICY_Q_KEYS:
                if key in fwd_out:  # (B, num_actions, 1) against (B,)
                    fwd_out[key] = torch.maximum(fwd_out[key], reference.view(-1, 1, 1))
        return super().compute_loss_for_module(module_id=module_id, config=config, batch=batch, fwd_out=fwd_out)


def reference_values(batch: dict[str, Any]) -> torch.Tensor:
    """Each transition's episode return under the behaviour that chose it: its reward, as every
    episode of the office is one day (checked: a batch with a transition that did not end its
    episode has no such reference here)."""
    if not bool(batch[Columns.TERMINATEDS].all()):
        raise ValueError("Cal-QL's reference value is the day's reward only where every episode is one day long")
    return batch[Columns.REWARDS].float()


class OfficeTQCTorchLearner(OfficeSACTorchLearner, TQCTorchLearner):
    """RLlib's TQC loss (quantile critics); SAC's target, Adam and temperature handling."""

    single_backward = False


class OfficeIQLTorchLearner(TargetsEveryStep, IQLTorchLearner):
    """RLlib's IQL loss, its targets after every gradient step."""

    @override(IQLTorchLearner)
    def after_gradient_based_update(self, *, timesteps: dict[str, Any]) -> None:
        # Learner's own bookkeeping, without DQN's once-per-call target update (TargetsEveryStep).
        Learner.after_gradient_based_update(self, timesteps=timesteps)


class OfficeMARWILTorchLearner(MARWILTorchLearner):
    """RLlib's MARWIL loss; the value targets are the days' rewards (one-day episodes)."""

    @override(MARWILTorchLearner)
    def compute_loss_for_module(self, *, module_id: str, config: Any, batch: dict[str, Any], fwd_out: dict[str, Any]):
        if Columns.VALUE_TARGETS not in batch:
            batch = {**batch, Columns.VALUE_TARGETS: reference_values(batch)}
        return super().compute_loss_for_module(module_id=module_id, config=config, batch=batch, fwd_out=fwd_out)
