"""The suite's SAC: RLlib's SAC Algorithm, Learner and RLModule on the suite's protocol.

The protocol (the day batches, the blending input, the books, the batch path of training_step)
is rllib_office.rl.protocol's, shared with the other RLlib algorithms the suite runs
(rllib_office.rl.offline_algorithms); here are SAC's learner (rllib_office.rl.learner: the
targets after every step, the fast paths) and the paper's networks (rllib_office.rl.module).
"""

from __future__ import annotations

from ray.rllib.algorithms.sac import SAC, SACConfig
from ray.rllib.core.rl_module.rl_module import RLModuleSpec
from ray.rllib.utils.annotations import override

from rllib_office.rl.learner import OfficeSACTorchLearner
from rllib_office.rl.module import SACMLPTorchRLModule
from rllib_office.rl.protocol import OFFICE, PLANNING_SAMPLING_TIMER, OfficeProtocol, ProtocolConfig
from rllib_office.rl.replay import EPISODE_BUFFER_TYPE

__all__ = ["OFFICE", "PLANNING_SAMPLING_TIMER", "OfficeSAC", "OfficeSACConfig"]


class OfficeSACConfig(ProtocolConfig, SACConfig):
    """SACConfig plus the suite's schedule (rllib_office.rl.protocol.ProtocolConfig)."""

    def __init__(self, algo_class: type | None = None) -> None:
        super().__init__(algo_class=algo_class or OfficeSAC)

    @override(SACConfig)
    def get_default_learner_class(self) -> type:
        return OfficeSACTorchLearner

    @override(SACConfig)
    def get_default_rl_module_spec(self) -> RLModuleSpec:
        return RLModuleSpec(module_class=SACMLPTorchRLModule)

    @override(SACConfig)
    def validate(self) -> None:
        super().validate()
        rllib_type = self.replay_buffer_config.get("type")
        if not self.is_offline and rllib_type != EPISODE_BUFFER_TYPE:
            self._value_error(
                f"replay_buffer_config['type'] {rllib_type!r} would not be used: the real days go into "
                f"transition_buffer_class; leave the type {EPISODE_BUFFER_TYPE!r} (RLlib's SAC checks it)"
            )


class OfficeSAC(OfficeProtocol, SAC):
    """RLlib's SAC on the suite's protocol (rllib_office.rl.protocol.OfficeProtocol)."""

    @classmethod
    @override(SAC)
    def get_default_config(cls) -> OfficeSACConfig:
        return OfficeSACConfig()
