"""The paper's polar-ray skeleton: rays from the box centre at a fixed angular step.

Rays start along i_B and turn about the box centre; the points between two adjacent rays form
one section, whose mean is p^O_i and whose nearest and farthest points from the centre are the
inner and outer boundaries p^in_i, p^out_i. The ordering starts after the widest empty angle.
It only describes an object that every ray meets at most once: ``polar_fit`` says whether the
cloud is such an object (no wrap-around, no ray meeting it twice, no ray running along it).
"""

from __future__ import annotations

import numpy as np

from leobt.perception.config import PerceptionConfig
from leobt.perception.skeleton import full_range, section_centres


def ray_sections(down: np.ndarray, raw: np.ndarray, step_deg: float) -> tuple[np.ndarray, np.ndarray, int]:
    """Section index of each downsampled and raw point, and the widest empty gap in rays."""
    bins = int(round(360.0 / step_deg))
    step = 2 * np.pi / bins

    def ray(points: np.ndarray) -> np.ndarray:
        return (np.floor(np.mod(np.arctan2(points[:, 1], points[:, 0]), 2 * np.pi) / step).astype(int)) % bins

    down_ray, raw_ray = ray(down), ray(raw)
    occupied = np.nonzero(np.bincount(down_ray, minlength=bins))[0]
    gaps = np.diff(np.concatenate([occupied, [occupied[0] + bins]]))
    widest = int(np.argmax(gaps))
    first = occupied[(widest + 1) % len(occupied)]
    down_section = (down_ray - first) % bins
    raw_section = (raw_ray - first) % bins
    raw_section[~np.isin(raw_ray, occupied)] = -1
    return down_section, raw_section, int(gaps[widest]) - 1


def polar_fit(down: np.ndarray, down_section: np.ndarray, empty_rays: int, config: PerceptionConfig) -> str:
    """'' when the polar method describes the cloud, else why not."""
    if empty_rays < 2:
        return "the object wraps around the box centre"
    radius = np.linalg.norm(down[:, :2], axis=1)
    order = np.argsort(down_section * (radius.max() + 1.0) + radius)  # by section, then radius (7x faster than lexsort)
    section, radius = down_section[order], radius[order]
    same = section[1:] == section[:-1]
    if np.any(np.diff(radius)[same] > config.polar_max_radial_gap_m):
        return "a ray meets the object twice"
    count = section.max() + 1
    low = np.full(count, np.inf)
    high = np.full(count, -np.inf)
    np.minimum.at(low, section, radius)
    np.maximum.at(high, section, radius)
    extent = (high - low)[np.isfinite(low)]
    if len(extent) < config.min_sections:
        return "too few rays meet the object"
    if extent.max() > config.polar_max_crossing_ratio * max(np.median(extent), config.voxel_m):
        return "a ray runs along the object"
    return ""


def crossing_unfit(down: np.ndarray, down_section: np.ndarray, config: PerceptionConfig) -> str:
    """'' when every ray crosses the centre line at least ``polar_min_crossing_deg`` steeply,
    else why not: a ray running obliquely along the object cuts a section of it that is no
    cross-section. The centre line is the skeleton's, without its end points (the smoothed
    means of the full sections), so that a rejection costs no skeleton."""
    occupied, sections = np.unique(down_section, return_inverse=True)
    first, last = full_range(sections, len(occupied))
    keep = (sections >= first) & (sections <= last)
    skeleton_xy = section_centres(down[keep], sections[keep] - first, last - first + 1, config.skeleton_smoothing)[:, :2]
    if len(skeleton_xy) < 3:
        return "too few rays meet the object"
    ahead = skeleton_xy[np.minimum(np.arange(len(skeleton_xy)) + 2, len(skeleton_xy) - 1)]
    behind = skeleton_xy[np.maximum(np.arange(len(skeleton_xy)) - 2, 0)]
    tangent = ahead - behind
    tangent /= np.maximum(np.linalg.norm(tangent, axis=1, keepdims=True), 1e-12)
    ray = skeleton_xy / np.maximum(np.linalg.norm(skeleton_xy, axis=1, keepdims=True), 1e-12)
    sine = np.abs(ray[:, 0] * tangent[:, 1] - ray[:, 1] * tangent[:, 0])
    worst = float(np.degrees(np.arcsin(np.clip(sine.min(), 0, 1))))
    if worst < config.polar_min_crossing_deg:
        return f"a ray crosses the object at {worst:.0f}° (< {config.polar_min_crossing_deg:g}°)"
    return ""
