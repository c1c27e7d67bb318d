# Random search: uniform points every day (after TOU's), told each day's bill only to pick the incumbent.
extends: blackbox_protocol.yaml
name: random_search
kind: random_search
description: Uniform random actions in [-1, 1], TOU's points first; the incumbent is the best day seen.
