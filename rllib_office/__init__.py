"""rllib-office: offline-online RL for office demand response on Ray RLlib.

Importing the package registers the office environment as `rllib_office/OfficeLearn-v0` and the
planning environment as `rllib_office/OfficePlanning-v0` with gymnasium and with RLlib
(`ray.tune.register_env`, the same names), so `gymnasium.make(...)` and
`config.environment("rllib_office/OfficeLearn-v0", env_config={...})` both work.
"""

from __future__ import annotations

import gymnasium as gym

from rllib_office.planning import PLANNING_ENV_ID
from rllib_office.sim.env import ENV_ID

__version__ = "0.1.0"

if ENV_ID not in gym.registry:
    gym.register(id=ENV_ID, entry_point="rllib_office.sim.env:OfficeEnv")
if PLANNING_ENV_ID not in gym.registry:
    gym.register(id=PLANNING_ENV_ID, entry_point="rllib_office.planning.env:PlanningEnv")

from rllib_office import noise  # noqa: E402
from rllib_office.rl import behaviour as _sac_behaviour  # noqa: E402, F401  (registers `sac`)
from rllib_office.rl.registration import register as _register_with_rllib  # noqa: E402

_register_with_rllib()
noise.install()
