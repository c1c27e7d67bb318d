"""The planning model: a learned stand-in for the office's workers, and the env it drives.

Pure torch and numpy (never ray): `config` (the validated hyperparameters), `model` (the MLP,
saved with its metadata), `fit` (its data and training), `env` (the planning environment),
`schedule` (how many planning days DAgger mixes in per real day).
"""

PLANNING_ENV_ID = "rllib_office/OfficePlanning-v0"  # `env.PlanningEnv`; here so registering it needs no torch
