"""Where the shipped config files live (one home: `tune_configs/` at the repository root)."""

from __future__ import annotations

from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent
CONFIG_DIR = PACKAGE_DIR.parent / "tune_configs"
SCENARIO_DIR = CONFIG_DIR / "scenarios"
DATASET_CONFIG_DIR = CONFIG_DIR / "datasets"
EXPERIMENT_DIR = CONFIG_DIR / "experiments"
SWEEP_DIR = CONFIG_DIR / "sweeps"
PLANNING_CONFIG_DIR = CONFIG_DIR / "planning"
DATASET_DIR = PACKAGE_DIR.parent / "offline_data"  # generated datasets (git-ignored)


def cache_dir() -> Path:
    """Where computed figures are cached (the harder offices' baselines): `$RLLIB_OFFICE_CACHE_DIR`,
    else `$XDG_CACHE_HOME/rllib-office`, else `~/.cache/rllib-office`. Safe to delete."""
    import os

    if os.environ.get("RLLIB_OFFICE_CACHE_DIR"):
        return Path(os.environ["RLLIB_OFFICE_CACHE_DIR"])
    xdg = os.environ.get("XDG_CACHE_HOME")
    return (Path(xdg) if xdg else Path.home() / ".cache") / "rllib-office"
