"""Scenario files: each module defines ``SCENARIO`` (see slung_mj.runs.scenario)."""
