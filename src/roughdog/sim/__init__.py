"""Simulation: the only package that imports mujoco (world, physics adapter, loop, video)."""
