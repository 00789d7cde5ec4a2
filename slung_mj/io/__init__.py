"""Sinks and readers: MCAP (mcap_log), Rerun (rerun_log, the only module that imports rerun), MP4 (video).

They read the trajectory Record's rows and never touch the physics.
"""
