"""The RLlib glue: the only part of the package that imports ray.rllib.

Importing it installs the suite's filter of Ray's noise (`rllib_office.noise`, plain logging):
Ray's worker processes import this package to unpickle the suite's classes, so the filter runs
there too.
"""

from rllib_office import noise

noise.install()
