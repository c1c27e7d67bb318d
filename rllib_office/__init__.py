"""rllib-office: offline-online RL for office demand response on Ray RLlib.

Importing the package registers the office environment as `rllib_office/OfficeLearn-v0` and the
planning environment as `rllib_office/OfficePlanning-v0` with gymnasium (by name: nothing of
the envs, torch or Ray is imported), so `gymnasium.make(...)` works, in Ray's workers too.
It imports nothing else: `rllib_office.sim` and `rllib_office.planning` never load Ray.
RLlib (Tune's registry, under the same names) learns the envs from
`rllib_office.rl.registration.register`, which the suite's `OfficeSACConfig` calls; the
dataset generator finds the `sac` behaviour through the `rllib_office.behaviours` entry point.
"""

from __future__ import annotations

import gymnasium as gym

from rllib_office.planning import PLANNING_ENV_ID
from rllib_office.sim.env import ENV_ID
from rllib_office.version import __version__

__all__ = ["ENV_ID", "PLANNING_ENV_ID", "__version__"]

if ENV_ID not in gym.registry:
    gym.register(id=ENV_ID, entry_point="rllib_office.sim.env:OfficeEnv")
if PLANNING_ENV_ID not in gym.registry:
    gym.register(id=PLANNING_ENV_ID, entry_point="rllib_office.planning.env:PlanningEnv")
