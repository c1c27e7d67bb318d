"""RLlib's CQL, TQC, IQL, MARWIL and BC, and Cal-QL, on the suite's protocol.

Each is RLlib's own AlgorithmConfig and Algorithm with the protocol's mixins before them in the
bases (rllib_office.rl.protocol: the day batches, the blending input, the books, the batch path
of training_step), and RLlib's learner with what that path needs (rllib_office.rl.offline_learners).
Nothing of an algorithm is written here: its loss, its networks and its defaults are RLlib's.

Networks: SAC, CQL and Cal-QL learn the paper's SAC networks (rllib_office.rl.module), so their
weights pass between them (a CQL pretraining fine-tuned by SAC or Cal-QL); TQC, IQL, MARWIL and
BC learn RLlib's own networks for them, sized by `sac.hidden` and `sac.activation`.
"""

from __future__ import annotations

from typing import Any

from ray.rllib.algorithms.bc import BC, BCConfig
from ray.rllib.algorithms.cql import CQL, CQLConfig
from ray.rllib.algorithms.iql import IQL, IQLConfig
from ray.rllib.algorithms.marwil import MARWIL, MARWILConfig
from ray.rllib.algorithms.tqc import TQC, TQCConfig
from ray.rllib.core.rl_module.rl_module import RLModuleSpec
from ray.rllib.utils.annotations import override

from rllib_office.rl.algorithm_registry import BUILTIN, registered, traits
from rllib_office.rl.offline_learners import (
    CalQLTorchLearner,
    CQLMLPTorchRLModule,
    OfficeCQLTorchLearner,
    OfficeIQLTorchLearner,
    OfficeMARWILTorchLearner,
    OfficeTQCTorchLearner,
)
from rllib_office.rl.protocol import OfficeProtocol, ProtocolConfig
from rllib_office.rl.sac import OfficeSACConfig


class OfficeCQLConfig(ProtocolConfig, CQLConfig):
    """RLlib's CQLConfig on the protocol, on the paper's SAC networks."""

    def __init__(self, algo_class: type | None = None) -> None:
        super().__init__(algo_class=algo_class or OfficeCQL)

    @override(CQLConfig)
    def get_default_learner_class(self) -> type:
        return OfficeCQLTorchLearner

    @override(CQLConfig)
    def get_default_rl_module_spec(self) -> RLModuleSpec:
        return RLModuleSpec(module_class=CQLMLPTorchRLModule)


class OfficeCQL(OfficeProtocol, CQL):
    @classmethod
    @override(CQL)
    def get_default_config(cls) -> OfficeCQLConfig:
        return OfficeCQLConfig()


class OfficeCalQLConfig(OfficeCQLConfig):
    """CQL with Cal-QL's calibrated regularizer (rllib_office.rl.offline_learners.CalQLTorchLearner)."""

    def __init__(self, algo_class: type | None = None) -> None:
        super().__init__(algo_class=algo_class or OfficeCalQL)

    @override(OfficeCQLConfig)
    def get_default_learner_class(self) -> type:
        return CalQLTorchLearner


class OfficeCalQL(OfficeCQL):
    @classmethod
    @override(OfficeCQL)
    def get_default_config(cls) -> OfficeCalQLConfig:
        return OfficeCalQLConfig()


class OfficeTQCConfig(ProtocolConfig, TQCConfig):
    """RLlib's TQCConfig on the protocol (RLlib's quantile-critic networks)."""

    def __init__(self, algo_class: type | None = None) -> None:
        super().__init__(algo_class=algo_class or OfficeTQC)

    @override(TQCConfig)
    def get_default_learner_class(self) -> type:
        return OfficeTQCTorchLearner


class OfficeTQC(OfficeProtocol, TQC):
    @classmethod
    @override(TQC)
    def get_default_config(cls) -> OfficeTQCConfig:
        return OfficeTQCConfig()


class OfficeIQLConfig(ProtocolConfig, IQLConfig):
    """RLlib's IQLConfig on the protocol (RLlib's IQL networks)."""

    def __init__(self, algo_class: type | None = None) -> None:
        super().__init__(algo_class=algo_class or OfficeIQL)

    @override(IQLConfig)
    def get_default_learner_class(self) -> type:
        return OfficeIQLTorchLearner


class OfficeIQL(OfficeProtocol, IQL):
    @classmethod
    @override(IQL)
    def get_default_config(cls) -> OfficeIQLConfig:
        return OfficeIQLConfig()


class OfficeMARWILConfig(ProtocolConfig, MARWILConfig):
    """RLlib's MARWILConfig on the protocol (offline only; RLlib's MARWIL networks)."""

    def __init__(self, algo_class: type | None = None) -> None:
        super().__init__(algo_class=algo_class or OfficeMARWIL)

    @override(MARWILConfig)
    def get_default_learner_class(self) -> type:
        return OfficeMARWILTorchLearner


class OfficeMARWIL(OfficeProtocol, MARWIL):
    @classmethod
    @override(MARWIL)
    def get_default_config(cls) -> OfficeMARWILConfig:
        return OfficeMARWILConfig()


class OfficeBCConfig(ProtocolConfig, BCConfig):
    """RLlib's BCConfig on the protocol (offline only; RLlib's BC network and MARWIL's learner)."""

    def __init__(self, algo_class: type | None = None) -> None:
        super().__init__(algo_class=algo_class or OfficeBC)


class OfficeBC(OfficeProtocol, BC):
    @classmethod
    @override(BC)
    def get_default_config(cls) -> OfficeBCConfig:
        return OfficeBCConfig()


CONFIG_CLASSES: dict[str, type[ProtocolConfig]] = {
    "sac": OfficeSACConfig,
    "cql": OfficeCQLConfig,
    "cal_ql": OfficeCalQLConfig,
    "tqc": OfficeTQCConfig,
    "iql": OfficeIQLConfig,
    "marwil": OfficeMARWILConfig,
    "bc": OfficeBCConfig,
}
assert set(CONFIG_CLASSES) == set(BUILTIN), "every built-in algorithm has its config class"


def config_class(name: str) -> type[ProtocolConfig]:
    """The AlgorithmConfig class of `algorithm: NAME` (the suite's, or a package's registered one)."""
    found = registered(name)
    return CONFIG_CLASSES[name] if found is None else found.config_class


def training_args(name: str, sac: dict[str, Any]) -> dict[str, Any]:
    """The experiment's `sac` fields `name` reads, under RLlib's names (AlgorithmTraits.family)."""
    common = {"gamma": sac["gamma"], "train_batch_size_per_learner": sac["batch_size"]}
    family = traits(name).family
    if family == "marwil":
        return {**common, "lr": sac["actor_lr"]}
    critics = {"actor_lr": sac["actor_lr"], "critic_lr": sac["critic_lr"], "tau": sac["tau"], "twin_q": sac["twin_q"]}
    if family == "iql":
        return {**common, **critics, "target_network_update_freq": 0}
    return {
        **common,
        **critics,
        "alpha_lr": sac["alpha_lr"],
        "adam_betas": tuple(sac["adam_betas"]),
        "initial_alpha": sac["initial_alpha"],
        "target_entropy": sac["target_entropy"],
        "n_step": 1,
        "lr": None,  # RLlib's SAC family takes the three lrs above and refuses a set `lr` (CQL sets one)
    }
