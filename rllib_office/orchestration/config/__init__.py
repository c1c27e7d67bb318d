"""The experiment and sweep configs: validated once at the edge, before Ray starts."""
