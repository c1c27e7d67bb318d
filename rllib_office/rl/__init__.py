"""The RLlib glue: the only part of the package that imports ray.rllib."""
