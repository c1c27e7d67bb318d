"""The SAC learner: RLlib's SAC loss, with the soft target update after every gradient step.

RLlib updates SAC's targets once per `Learner.update` call. The suite hands the learner many
minibatches per call (one call per training iteration, the cheap path), so the targets are
updated after each minibatch's step instead: the classic SAC schedule, tau per gradient step.

A critic warm-up (`actor_starts_days`): until the run has that many real days, the policy's
optimizer does not step (the critics and the temperature do). The idea: a fine-tuned controller's
critics, fit on simulated days, first fit the target office. Measured on the quickstart it made
the fine-tuning rise worse, not better (docs/quickstart.md); it is off (0) by default.
"""

from __future__ import annotations

import functools
import operator
from typing import Any

import torch
from ray.rllib.algorithms.sac.torch.sac_torch_learner import SACTorchLearner
from ray.rllib.core import ALL_MODULES
from ray.rllib.core.learner.learner import Learner
from ray.rllib.core.rl_module.apis import TargetNetworkAPI
from ray.rllib.utils.annotations import override
from ray.rllib.utils.metrics import NUM_ENV_STEPS_SAMPLED_LIFETIME, TD_ERROR_KEY

LOG_ALPHA = "log_alpha"  # key of the temperature in the learner's state
POLICY_OPTIMIZER = "policy"  # SACTorchLearner's name of the actor's optimizer


class _LatestLossStats:
    """What RLlib's SAC loss logs, held back: the learner's MetricsLogger while the loss runs.

    The loss logs a dozen values per minibatch with `window=1`, so each reduce keeps only the
    last minibatch's, and logging them for every minibatch cost about 2% of an update in the
    MetricsLogger's own Python (docs/speed.md). This keeps the latest call per key and hands it
    to the logger once per update (`flush`): the same values reach the same Stats. Any other
    call passes through to the logger.
    """

    def __init__(self, metrics: Any) -> None:
        self.metrics = metrics
        self.latest: dict[tuple[str, Any], tuple[Any, dict[str, Any]]] = {}

    def log_value(self, key: Any, value: Any, **kwargs: Any) -> None:
        if kwargs.get("window") != 1:
            return self.metrics.log_value(key, value, **kwargs)
        self.latest["value", key] = (value, kwargs)

    def log_dict(self, values: dict[str, Any], *, key: Any = (), **kwargs: Any) -> None:
        if kwargs.get("window") != 1:
            return self.metrics.log_dict(values, key=key, **kwargs)
        self.latest["dict", key] = (values, kwargs)

    def __getattr__(self, name: str) -> Any:
        return getattr(self.metrics, name)

    def flush(self) -> None:
        """Log the held-back calls, in the order they were first made."""
        for (kind, key), (value, kwargs) in self.latest.items():
            if kind == "dict":
                self.metrics.log_dict(value, key=key, **kwargs)
            else:
                self.metrics.log_value(key, value, **kwargs)
        self.latest.clear()


class TargetsEveryStep:
    """A TorchLearner mixin (before the learner in the bases): every module's target networks
    follow each gradient step (tau per minibatch), not each `Learner.update` call, which hands
    the learner many minibatches on the suite's batch path. The learner's own once-per-call
    target update (DQN's `after_gradient_based_update`) is then to be skipped by the subclass."""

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

    def _update(self, batch: dict[str, Any]) -> tuple[Any, Any, Any]:
        out = super()._update(batch)
        with torch.no_grad():
            for main, target, tau in self._polyak:  # target <- tau main + (1 - tau) target
                torch._foreach_lerp_(target, main, tau)
        return out


class OfficeSACTorchLearner(TargetsEveryStep, SACTorchLearner):
    """SACTorchLearner whose target networks follow every gradient step."""

    # False: RLlib's backward pass per optimizer (the test of the single pass compares both ways).
    single_backward: bool = True
    # False: RLlib's loss logs its stats for every minibatch (the fast-path test compares both).
    latest_loss_stats: bool = True

    @override(SACTorchLearner)
    def build(self) -> None:
        super().build()
        # The policy optimizers' parameters, which the critic warm-up leaves unstepped.
        self._policy_params = {
            pid
            for module_id in self._module_optimizers
            for name, optim in self.get_optimizers_for_module(module_id)
            if name == POLICY_OPTIMIZER
            for pid in self.filter_param_dict_for_optimizer(self._params, optim)
        }
        self._actor_frozen = False
        self._loss_stats = _LatestLossStats(self.metrics)

    @override(SACTorchLearner)
    def compute_loss_for_module(self, **kwargs: Any) -> Any:
        """RLlib's SAC loss, its logged stats held back until the update's end (`_LatestLossStats`)."""
        if not self.latest_loss_stats:
            return super().compute_loss_for_module(**kwargs)
        metrics, self.metrics = self.metrics, self._loss_stats
        self._loss_stats.metrics = metrics  # the learner's logger of now, should RLlib replace it
        try:
            return super().compute_loss_for_module(**kwargs)
        finally:
            self.metrics = metrics

    @override(SACTorchLearner)
    def update(self, *args: Any, timesteps: dict[str, Any] | None = None, **kwargs: Any) -> Any:
        # The algorithm passes the run's real days with every call (OfficeProtocol._learn).
        days = int((timesteps or {}).get(NUM_ENV_STEPS_SAMPLED_LIFETIME, 0))
        self._actor_frozen = days < self.config.actor_starts_days
        return super().update(*args, timesteps=timesteps, **kwargs)

    @override(SACTorchLearner)
    def configure_optimizers_for_module(self, module_id: str, config: Any = None) -> None:
        super().configure_optimizers_for_module(module_id, config)
        betas = tuple(self.config.get_config_for_module(module_id).adam_betas)
        for _, optim in self.get_optimizers_for_module(module_id):
            for group in optim.param_groups:
                group["betas"] = betas

    @override(SACTorchLearner)
    def compute_gradients(self, loss_per_module: dict[str, Any], **kwargs: Any) -> dict[Any, Any]:
        """One backward pass of the sum of SAC's losses, in place of RLlib's one per optimizer.

        Each loss reaches only its own optimizer's parameters: the critics' targets are detached,
        the actor's loss sees the critics with their parameters' `requires_grad` off (RLlib's
        forward pass) and the temperature detached, and the temperature's loss sees log pi
        detached. So in the sum every parameter's gradient comes from one loss alone, through the
        same operations, with the sum's upstream gradient 1.0 passed on unchanged: the same bits
        as four passes, for one walk of the graph.
        """
        if not self.single_backward:
            return super().compute_gradients(loss_per_module, **kwargs)
        params: dict[Any, torch.Tensor] = {}
        for module_id in set(loss_per_module) - {ALL_MODULES}:
            for _, optim in self.get_optimizers_for_module(module_id):
                optim.zero_grad(set_to_none=True)
                params.update(self.filter_param_dict_for_optimizer(self._params, optim))
        losses = list(self._temp_losses.values())
        self._temp_losses.clear()
        functools.reduce(operator.add, losses).backward()
        return {pid: p.grad for pid, p in params.items()}

    @override(SACTorchLearner)
    def apply_gradients(self, gradients_dict: dict[str, Any]) -> None:
        """RLlib's step, with one finiteness check of all gradients in place of two per tensor.

        RLlib checks each gradient (and zeroes its non-finite values), then checks each parameter's
        gradient again before stepping: about 80 small ops per update here. When all are finite
        both checks pass, and one fused norm over all gradients says so (any inf or NaN makes it
        non-finite); then each optimizer steps, as RLlib's path would. Otherwise, or with an lr
        schedule or a grad scaler, RLlib's own path runs (a norm that overflows on finite values
        takes it too: the same result, slower).
        """
        if self._actor_frozen:  # critic warm-up: the policy's optimizer skips its step
            gradients_dict = {pid: g for pid, g in gradients_dict.items() if pid not in self._policy_params}
            for pid in self._policy_params:
                self._params[pid].grad = None  # Adam leaves a parameter without a gradient as it is
        grads = list(gradients_dict.values())
        if (
            self.config.torch_skip_nan_gradients
            or self._lr_scheduler_classes is not None
            or self._grad_scalers is not None
            or not grads
            or any(g is None for g in grads)
            or not bool(torch.isfinite(torch.stack(torch._foreach_norm(grads))).all())
        ):
            return super().apply_gradients(gradients_dict)
        for pid, grad in gradients_dict.items():
            self._params[pid].grad = grad
        for module_id, optimizer_names in self._module_optimizers.items():
            for name in optimizer_names:
                self.get_optimizer(module_id, name).step()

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
        self._loss_stats.flush()  # the held-back loss stats, before the update's reduce
        # RLlib's SAC loss logs every transition's TD error as a series, for a prioritized replay
        # to read back; the suite's replay is uniform and nothing reads it, but the series rode
        # in every iteration's result to Tune: 2,560 floats a result online, 25,600 pretraining
        # (55 KB and 550 KB of result.json, with Tune's driver and the trial idle while it is
        # encoded). Dropped here, before the update's reduce; its mean (`td_error_mean`) stays.
        for module_id in self.module.keys():
            self.metrics.delete(module_id, TD_ERROR_KEY, key_error=False)
