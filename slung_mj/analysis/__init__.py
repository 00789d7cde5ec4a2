"""Analysis on the Simulator directly (no sinks): derivatives and linear models."""
