"""The package's version, in a module of its own so that any subpackage can read it without
importing the package root's registrations."""

__version__ = "0.1.0"
