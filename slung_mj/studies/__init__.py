"""Studies built on the model and analysis: stability sweeps, validation against Padfield, the sling vibration study."""
