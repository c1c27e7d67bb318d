"""A pretrained policy moved into a new run (`initial_weights`): the weights, not the training.

An offline-to-online run starts from a pretraining's checkpoint: its RLModule's weights (RLlib's
own component restore, which also gives them to the env runners) and, unless the run asks for
a fresh one, SAC's temperature. The optimizers and the rest of the learner's state start fresh,
so this is not a resume: the run's own checkpoints are restored by RLlib (`restore_from_path`).
"""

from __future__ import annotations

import pickle
from pathlib import Path
from typing import Any

import numpy as np
import torch
from ray.rllib.core import COMPONENT_LEARNER, COMPONENT_LEARNER_GROUP, COMPONENT_RL_MODULE
from ray.rllib.core.rl_module.torch import TorchRLModule
from ray.rllib.utils.checkpoints import Checkpointable

from rllib_office.pretrained.bundle import is_bundle, read_bundle
from rllib_office.rl.learner import LOG_ALPHA

# The RLModule inside an algorithm checkpoint (and the component name that restores it).
MODULE_COMPONENT = f"{COMPONENT_LEARNER_GROUP}/{COMPONENT_LEARNER}/{COMPONENT_RL_MODULE}"


def load_module_weights(algo: Any, checkpoint: str | Path, with_alpha: bool) -> None:
    """`algo`'s RLModule weights from the algorithm checkpoint or pretrained bundle `checkpoint`
    (the env runners get them too), and the temperature too when `with_alpha`
    (`initial_alpha_from_weights`)."""
    path = Path(checkpoint)
    if is_bundle(path):
        weights, log_alpha, _ = read_bundle(path)  # sha256 checked first
        module_state = {mid: {k: torch.from_numpy(v.copy()) for k, v in p.items()} for mid, p in weights.items()}
        # Algorithm.set_state sets the learners' modules and syncs the env runners' weights, as
        # the component restore does for a checkpoint.
        algo.set_state({COMPONENT_LEARNER_GROUP: {COMPONENT_LEARNER: {COMPONENT_RL_MODULE: module_state}}})
    else:
        algo.restore_from_path(path / MODULE_COMPONENT, component=MODULE_COMPONENT)
        log_alpha = _log_alpha(path) if with_alpha else None
    if with_alpha and log_alpha:
        algo.learner_group.foreach_learner(lambda learner: learner.set_log_alpha(log_alpha))


def checkpoint_weights(checkpoint: str | Path) -> tuple[dict[str, dict[str, np.ndarray]], dict[str, float] | None]:
    """The RLModule parameters (module id -> name -> array) and SAC's log temperatures kept in
    the algorithm checkpoint `checkpoint`: what a pretrained bundle keeps of it. Reads the
    checkpoint's own pickles, so only for checkpoints this suite wrote."""
    modules = Path(checkpoint) / MODULE_COMPONENT
    weights: dict[str, dict[str, np.ndarray]] = {}
    for state_file in sorted(modules.glob(f"*/{TorchRLModule.STATE_FILE_NAME}.pkl")):
        with state_file.open("rb") as f:
            weights[state_file.parent.name] = {k: np.asarray(v) for k, v in pickle.load(f).items()}
    if not weights:
        raise FileNotFoundError(f"{modules}: no module state ({TorchRLModule.STATE_FILE_NAME}.pkl) in the checkpoint")
    return weights, _log_alpha(Path(checkpoint))


def _log_alpha(checkpoint: Path) -> dict[str, float] | None:
    """SAC's log temperatures in the checkpoint's learner state file (Checkpointable's name for
    it; RLlib writes pickle unless asked for msgpack), read for them alone: the optimizers there
    stay unused."""
    learner_state = checkpoint / COMPONENT_LEARNER_GROUP / COMPONENT_LEARNER / f"{Checkpointable.STATE_FILE_NAME}.pkl"
    if not learner_state.exists():
        return None
    with learner_state.open("rb") as f:
        return pickle.load(f).get(LOG_ALPHA)
