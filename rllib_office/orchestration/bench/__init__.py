"""Benchmarks (`rllib-office bench ...`): figures printed, never timed tests."""
