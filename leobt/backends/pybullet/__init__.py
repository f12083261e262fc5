"""The PyBullet backend: the packing cell simulated headless, in lockstep with the tree."""
