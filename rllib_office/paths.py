"""Where the shipped config files live (one home: `tune_configs/` at the repository root)."""

from __future__ import annotations

from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent
CONFIG_DIR = PACKAGE_DIR.parent / "tune_configs"
SCENARIO_DIR = CONFIG_DIR / "scenarios"
DATASET_CONFIG_DIR = CONFIG_DIR / "datasets"
DATASET_DIR = PACKAGE_DIR.parent / "offline_data"  # generated datasets (git-ignored)
