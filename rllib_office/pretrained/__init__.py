"""Pretrained policies shipped with the package, each a bundle folder named for the experiment
that made it (`rllib_office.pretrained.bundle`); an experiment's `init_from` names one by that
name (`init_from: pretrain_sac`), as `pretrain.dataset` names a shipped dataset."""

from __future__ import annotations

from pathlib import Path

from rllib_office.pretrained.bundle import is_bundle

SHIPPED_DIR = Path(__file__).resolve().parent


def shipped_pretraining(value: str) -> Path | None:
    """The shipped bundle `value` names, or None when `value` is a path (it has a `/`, starts
    with `.` or `~`) or names none."""
    if "/" in value or value.startswith((".", "~")):
        return None
    folder = SHIPPED_DIR / value
    return folder if is_bundle(folder) else None


def shipped_names() -> list[str]:
    return sorted(p.name for p in SHIPPED_DIR.iterdir() if is_bundle(p))
