"""collocation."""
