"""A Ray cluster: `rllib-office submit` as a Ray job."""
