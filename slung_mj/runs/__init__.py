"""Running scenarios: scenario definitions, the run loop, the sampling of the record, and run status."""
