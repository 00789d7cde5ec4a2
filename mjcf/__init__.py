"""MJCF data files of slung-mj (a data package so that they install with the code)."""
