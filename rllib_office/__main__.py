"""`python -m rllib_office` is the `rllib-office` command (for a checkout run without installing)."""

from rllib_office.cli import main

main()
