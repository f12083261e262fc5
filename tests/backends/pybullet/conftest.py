"""Fixtures of the PyBullet tests (helpers live in pybullet_scenes.py)."""

from pybullet_scenes import make_backend  # noqa: F401  (a fixture)
