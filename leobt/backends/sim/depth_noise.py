"""The depth camera's error model, applied to a rendered (ideal) depth image.

A RealSense L515 (the paper's camera) measures about 1 mm of noise at 1 m and returns nothing
for a few % of the pixels on foam. It is a time-of-flight LiDAR: its range noise grows in
proportion to the range (a stereo camera's grows with its square), as in the synthetic frames'
model (leobt.perception.synthetic). The model: seeded Gaussian noise of standard deviation
noise_m·(z / 1 m), and dropout pixels (uniformly random, share ``dropout``) set to 0, the value a
RealSense driver gives for "no return".
"""

from __future__ import annotations

import numpy as np

NO_RETURN = 0.0
"""The depth of a pixel without a measurement, as the RealSense drivers report it."""


def noisy_depth(depth_m: np.ndarray, rng: np.random.Generator, noise_m: float, dropout: float) -> np.ndarray:
    """The ideal depth image with the L515 noise and dropout; pixels already 0 stay 0."""
    if not 0.0 <= dropout < 1.0:
        raise ValueError(f"dropout must be in [0, 1), got {dropout}")
    depth = np.asarray(depth_m, dtype=float)
    measured = depth + rng.standard_normal(depth.shape, dtype=np.float32) * (noise_m * depth)
    lost = (rng.random(depth.shape, dtype=np.float32) < dropout) | (depth <= 0.0)
    return np.where(lost, NO_RETURN, measured)
