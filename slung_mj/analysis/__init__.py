"""Analysis on the Simulator directly (no sinks): trim, linearisation and modes."""
