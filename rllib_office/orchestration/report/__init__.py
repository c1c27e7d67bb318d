"""Finished runs to figures and tables: `rllib-office report` and `export`."""
