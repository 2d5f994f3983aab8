"""Simulated world of the task-space selection workspace: stereo head, objects, scripted teacher."""
