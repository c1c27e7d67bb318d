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

LOG_ALPHA = "log_alpha"  # key of the temperature in the learner's state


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
    def get_state(self, *args: Any, **kwargs: Any) -> dict[str, Any]:
        # RLlib 2.60 keeps SAC's temperature out of the learner's state: a restored run would
        # restart alpha from `initial_alpha`. The suite checkpoints it (the old stack did too:
        # log_alpha was a model parameter there).
        state = super().get_state(*args, **kwargs)
        state[LOG_ALPHA] = {mid: float(v.detach().cpu().item()) for mid, v in self.curr_log_alpha.items()}
        return state

    @override(SACTorchLearner)
    def set_state(self, state: dict[str, Any]) -> None:
        log_alpha = state.pop(LOG_ALPHA, None)
        super().set_state(state)
        if log_alpha:
            self.set_log_alpha(log_alpha)

    def set_log_alpha(self, values: dict[str, float]) -> None:
        """Set each module's log temperature in place (its optimizer keeps the same tensor)."""
        with torch.no_grad():
            for mid, value in values.items():
                self.curr_log_alpha[mid].fill_(value)

    @override(SACTorchLearner)
    def after_gradient_based_update(self, *, timesteps: dict[str, Any]) -> None:
        # Learner's own bookkeeping (lr schedules), without DQN's once-per-call target update.
        Learner.after_gradient_based_update(self, timesteps=timesteps)
