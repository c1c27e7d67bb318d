"""Configs to Ray Tune runs: `train` (one trial) and `sweep` (many), their folders and tables."""
