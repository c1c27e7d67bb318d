"""The SAC learner: RLlib's SAC loss, with the soft target update after every gradient step.

RLlib updates SAC's targets once per `Learner.update` call. The suite hands the learner many
minibatches per call (one call per training iteration, the cheap path), so the targets are
updated after each minibatch's step instead: the classic SAC schedule, tau per gradient step.
"""

from __future__ import annotations

from typing import Any

import torch
from ray.rllib.algorithms.sac.torch.sac_torch_learner import SACTorchLearner
from ray.rllib.core.learner.learner import Learner
from ray.rllib.core.rl_module.apis import TargetNetworkAPI
from ray.rllib.utils.annotations import override


class OfficeSACTorchLearner(SACTorchLearner):
    """SACTorchLearner whose target networks follow every gradient step."""

    @override(SACTorchLearner)
    def build(self) -> None:
        super().build()
        # (main, target, tau) per module, as flat tensor lists for in-place polyak averaging.
        self._polyak: list[tuple[list[torch.Tensor], list[torch.Tensor], float]] = []
        for module_id, module in self.module._rl_modules.items():
            inner = module.unwrapped()
            if isinstance(inner, TargetNetworkAPI):
                main, target = [], []
                for main_net, target_net in inner.get_target_network_pairs():
                    main += [p.data for p in main_net.parameters()]
                    target += [p.data for p in target_net.parameters()]
                self._polyak.append((main, target, self.config.get_config_for_module(module_id).tau))

    @override(SACTorchLearner)
    def configure_optimizers_for_module(self, module_id: str, config: Any = None) -> None:
        super().configure_optimizers_for_module(module_id, config)
        betas = tuple(self.config.get_config_for_module(module_id).adam_betas)
        for _, optim in self.get_optimizers_for_module(module_id):
            for group in optim.param_groups:
                group["betas"] = betas

    @override(SACTorchLearner)
    def _update(self, batch: dict[str, Any]) -> tuple[Any, Any, Any]:
        out = super()._update(batch)
        with torch.no_grad():
            for main, target, tau in self._polyak:  # target <- tau main + (1 - tau) target
                torch._foreach_lerp_(target, main, tau)
        return out

    @override(SACTorchLearner)
    def after_gradient_based_update(self, *, timesteps: dict[str, Any]) -> None:
        # Learner's own bookkeeping (lr schedules), without DQN's once-per-call target update.
        Learner.after_gradient_based_update(self, timesteps=timesteps)
