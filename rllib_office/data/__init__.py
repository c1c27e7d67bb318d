"""Offline datasets of simulated days, in the columns RLlib's offline input reads as they are.

config (what to simulate) -> plan (variants, seeds, shards) -> generate (Ray tasks, the writer)
-> a folder of Parquet or JSON-lines files and metadata.json -> validate / summary (trust it).
Pure numpy and pyarrow plus Ray tasks; never imports ray.rllib.
"""
