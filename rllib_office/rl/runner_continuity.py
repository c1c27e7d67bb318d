"""The driver's env runner across a checkpoint, so a resumed online run samples what an
uninterrupted one would.

RLlib rebuilds the env runner on restore and keeps none of its envs' state. Its first sample then
starts with a seeded reset, while the uninterrupted runner's envs wait on gymnasium's next-step
autoreset (every one-day episode has ended). Two streams differ from there:
- the sub-envs' generators (seeded again instead of continuing: a noisy office's workers, a
  real-time-price office's profiles): the checkpoint keeps them, and the rebuilt envs continue
  from them at that reset (`OfficeEnv.continue_generator`);
- torch's: the uninterrupted runner first computes exploring actions for the ended days'
  observations (gymnasium ignores them in the autoreset step), one draw from the action
  distribution per sub-env. The restored runner makes that draw once, before its first exploring
  sample (a deterministic sample draws nothing).
Only the driver's own env runner (`num_env_runners: 0`, the shipped configs): a remote runner's
torch stream lives in its process, outside the checkpoint.
"""

from __future__ import annotations

from typing import Any

import torch

from rllib_office.sim.env import OfficeEnv


def _office_envs(runner: Any) -> list[OfficeEnv]:
    return [env.unwrapped for env in runner.env.unwrapped.envs]


class RunnerContinuity:
    """Whether the driver's env runner has stepped its envs (they wait on an autoreset), their
    generators for a checkpoint, and the one catch-up draw a restored runner owes."""

    def __init__(self) -> None:
        self.stepped = False  # the runner's envs have ended days and wait on an autoreset
        self._owed_draw = False  # restored: the first exploring sample draws the ended days' actions first

    def get_state(self, runner: Any) -> dict[str, Any]:
        generators = [env.np_random.bit_generator.state for env in _office_envs(runner)] if self.stepped else None
        return {"stepped": self.stepped, "generators": generators}

    def set_state(self, runner: Any, state: dict[str, Any] | None) -> None:
        """Restore into a freshly built runner (one that has not sampled: Tune's resume builds one)."""
        if not state or not state["stepped"]:
            return
        for env, generator in zip(_office_envs(runner), state["generators"], strict=True):
            env.continue_generator(generator)
        self.stepped = self._owed_draw = True

    def before_sample(self, runner: Any, explore: bool) -> None:
        if self._owed_draw and explore:
            module = runner.module
            width = 2 * module.action_space.shape[0]  # the squashed Gaussian's inputs: mean and log std
            dist = module.get_exploration_action_dist_cls().from_logits(torch.zeros(runner.num_envs, width))
            dist.sample()
        self._owed_draw = False  # either way the ended days' actions are behind the runner now
        self.stepped = True
