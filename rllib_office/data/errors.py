"""The error a damaged or mismatched dataset raises: one line naming the file and the fault."""

from __future__ import annotations

from rllib_office.errors import ConfigError


class DatasetError(ConfigError):
    """A dataset on disk is incomplete, corrupt or not what its metadata.json says.

    A ConfigError, so the CLI prints it as one line and exits 2 like any user-facing mistake.
    """
