"""What SAC's online training step learns from: the blending input.

The real days go into the replay buffer as they are deployed. DAgger's mixer (or Reverse
DAgger's, rl/ensemble_mixing.py) adds its planning days beside them, at the ratio only the mixer
knows, and learns its model from the real days. Balanced replay (`offline_fraction`) draws a fixed
share of every minibatch from the pretraining's dataset. `OfficeSAC` hands this one object its
real days and asks it for minibatches; it never sees how they were mixed.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from ray.rllib.core.columns import Columns

from rllib_office.rl.day_batch import DayBatch
from rllib_office.rl.replay import TransitionReplayBuffer, blended_sample


class BlendingInput:
    """The real days' replay buffer, the mixer's planning days and balanced replay's offline rows."""

    def __init__(
        self,
        replay: TransitionReplayBuffer,
        mixer: Any | None = None,
        offline: TransitionReplayBuffer | None = None,
        offline_fraction: float = 0.0,
    ) -> None:
        self.replay = replay
        self.mixer = mixer  # PlanningMixer, EnsembleMixer or None (plain SAC)
        self.offline = offline  # None: real (and planning) rows only
        self.offline_fraction = float(offline_fraction)

    def add_real(self, days: DayBatch) -> None:
        """Deployed days: their transitions into the buffer, their points and demand to the mixer."""
        self.replay.add(days.columns())
        if self.mixer is not None and len(days):
            self.mixer.observe(*days.model_data())

    def add_planning(self, module: Any, real_days: int) -> int:
        """The mixer's planning days for this iteration's `real_days` (rolled out with `module`'s
        exploration policy) into the buffer; how many (0 without a mixer or a model yet)."""
        if self.mixer is None:
            return 0
        columns = self.mixer.sample(module, real_days)
        if columns is None:
            return 0
        self.replay.add(columns)
        return len(columns[Columns.REWARDS])

    def sample(self, n_updates: int, batch_size: int) -> dict[str, np.ndarray]:
        """The rows of `n_updates` minibatches in order: from the buffer alone, or each minibatch
        blended with the offline rows (rl/replay.py `blended_sample`)."""
        if self.offline is None:
            return self.replay.sample(n_updates * batch_size)
        return blended_sample(self.replay, self.offline, n_updates, batch_size, self.offline_fraction)

    # -- state (the keys OfficeSAC's checkpoints have always carried) ---------------------------
    def get_state(self) -> dict[str, Any]:
        return {
            "replay": self.replay.get_state(),
            "mixer": self.mixer.get_state() if self.mixer else None,
            # the offline rows are read again from their dataset: only their sampler is saved
            "offline_replay_rng": self.offline.rng_state() if self.offline else None,
        }

    def set_state(self, state: dict[str, Any]) -> None:
        if state.get("replay") is not None:
            self.replay.set_state(state["replay"])
        if state.get("mixer") is not None and self.mixer is not None:
            self.mixer.set_state(state["mixer"])
        if state.get("offline_replay_rng") is not None and self.offline is not None:
            self.offline.set_rng_state(state["offline_replay_rng"])
