"""Perception: from a top-view depth frame to the hybrid geometric model (paper, Online 3D Vision).

Plain numpy/scipy; knows nothing of simulators or robots.
"""

from leobt.perception.config import PerceptionConfig
from leobt.perception.frame import DepthFrame, FrameError
from leobt.perception.hybrid_model import HybridModel
from leobt.perception.pipeline import Perception, perceive

__all__ = ["DepthFrame", "FrameError", "HybridModel", "Perception", "PerceptionConfig", "perceive"]
