"""Aerodynamics: pure functions and small models of state and controls, no MuJoCo."""
