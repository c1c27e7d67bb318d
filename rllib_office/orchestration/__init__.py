"""Orchestration: configs to runs (Tune, the CLI's work), runs to tables and figures."""
