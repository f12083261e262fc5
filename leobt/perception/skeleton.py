"""The ordered skeleton P^O from a cloud cut into sections, and the paper's l_O and d_O.

Both skeleton methods (polar rays, geodesic graph) cut the object into ordered sections; here
each section gives one skeleton point p^O_i, an inner and an outer boundary point p^in_i,
p^out_i (the extremes across the object), and a width.

- p^O_i: the section's mean (as the paper has it) moved across the local tangent onto the top
  ridge (``section_widths``), then smoothed by a few passes of a [1, 2, 1]/4 filter. The mean
  leans towards the camera, whose side of the object is seen further down (8 mm on the 98 mm
  pillow: arcs about the box came out 2 % short), and on the graph's slices of a wide object
  it wandered sideways by several millimetres (the pillow's straight and S shapes 3–6 % long);
  the ridge lies above the axis of a rod lying on its support.
- l_O = Σ‖p^O_i − p^O_{i−1}‖ (paper eq. geometry), over the skeleton with its two end points:
  the section means stop half a section short of each end, so the skeleton is extended out of
  each end, along the slope of a quadratic fitted to the centres within a width of it, to the
  farthest point of the end sections lying within d_O/4 of that line.
- d_O: per section, twice the distance from the top ridge to the extreme on the side turned to
  the camera (``section_widths``: the far side is hidden), the median over the sections.
- With ``sampling_correction`` the two end points are pushed out by half a pixel footprint: the
  extreme samples of a surface sampled every h lie on average h/2 inside its edge.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from leobt.geometry.correspondence import cumulative_length


@dataclass(frozen=True)
class Skeleton:
    """Ordered sections: ``points`` (N, 3) includes the two end points; z is the top surface."""

    points: np.ndarray
    inner: np.ndarray
    outer: np.ndarray
    widths: np.ndarray
    method: str

    @property
    def length_m(self) -> float:
        return float(cumulative_length(self.points)[-1])

    @property
    def width_m(self) -> float:
        """d_O: the mean section width, the two end sections left out when there are others."""
        inner = self.widths[1:-1] if len(self.widths) > 2 else self.widths
        return float(np.median(inner))

    def reversed(self) -> Skeleton:
        return replace(self, points=self.points[::-1], inner=self.inner[::-1], outer=self.outer[::-1], widths=self.widths[::-1])


def _group_means(values: np.ndarray, groups: np.ndarray, count: int) -> np.ndarray:
    counts = np.bincount(groups, minlength=count)
    return np.column_stack([np.bincount(groups, values[:, k], minlength=count) for k in range(values.shape[1])]) / counts[:, None]


def _group_extremes(values: np.ndarray, groups: np.ndarray, count: int) -> tuple[np.ndarray, np.ndarray]:
    """Indices of the smallest and largest value in each group (groups 0 … count−1, none empty;
    on ties the first and the last index): group minima and maxima by ``ufunc.at``, 10x faster
    than sorting by group and value."""
    low, high = np.full(count, np.inf), np.full(count, -np.inf)
    np.minimum.at(low, groups, values)
    np.maximum.at(high, groups, values)
    index = np.arange(len(values))
    at_low, at_high = values == low[groups], values == high[groups]
    first, last = np.full(count, len(values)), np.full(count, -1)
    np.minimum.at(first, groups[at_low], index[at_low])
    np.maximum.at(last, groups[at_high], index[at_high])
    return first, last


def smooth_polyline(points: np.ndarray, passes: int) -> np.ndarray:
    """``passes`` of the weighted [1, 2, 1]/4 filter along an ordered polyline, ends held: the
    section means jitter by a millimetre or two, which would lengthen l_O by a few percent."""
    points = points.copy()
    for _ in range(passes if len(points) > 2 else 0):
        points[1:-1] = (points[:-2] + 2 * points[1:-1] + points[2:]) / 4
    return points


def full_range(sections: np.ndarray, count: int) -> tuple[int, int]:
    """The first and last of the sections 0 … count−1 holding at least 0.8 of the median count:
    end sections holding only a corner of the object (or an oblique cut of its end) give poor
    means, so they are left to the skeleton's end points."""
    counts = np.bincount(sections, minlength=count)
    full = np.nonzero(counts >= 0.8 * np.median(counts))[0]
    return int(full[0]), int(full[-1])


def section_centres(points: np.ndarray, sections: np.ndarray, count: int, smoothing: int) -> np.ndarray:
    """The smoothed means (count, 3) of the sections 0 … count−1 (none empty), z their top."""
    centres = _group_means(points, sections, count)
    top = np.full(count, -np.inf)
    np.maximum.at(top, sections, points[:, 2])
    centres[:, 2] = top
    return smooth_polyline(centres, smoothing)


def section_widths(across: np.ndarray, z: np.ndarray, sections: np.ndarray, count: int, facing: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(ridge, width) of each section from its raw points' signed offsets ``across`` the
    skeleton and heights ``z``; ``facing`` (±1) is the side of each section turned to the camera.

    The far side of a rod is hidden (a circle shows its far half only down to the silhouette,
    r·cos α from the axis), the near side is seen to its extreme, and a rod lying on its
    support is symmetric about the vertical plane through its top ridge. So the ridge is the
    midpoint of the points within a quarter of the half-width of the top (they span ±0.7 r on a
    circle, the whole face on a square, and lie above the hidden part for views up to 48° off
    the vertical), and d_O = 2 × (near extreme − ridge).
    """
    t = across * facing[sections]
    low = np.full(count, np.inf)
    high = np.full(count, -np.inf)
    top = np.full(count, -np.inf)
    np.minimum.at(low, sections, t)
    np.maximum.at(high, sections, t)
    np.maximum.at(top, sections, z)
    band = z >= top[sections] - (high - low)[sections] / 8
    band_low = np.full(count, np.inf)
    band_high = np.full(count, -np.inf)
    np.minimum.at(band_low, sections[band], t[band])
    np.maximum.at(band_high, sections[band], t[band])
    ridge = (band_low + band_high) / 2
    return ridge * facing, 2 * (high - ridge)


def _end_direction(centres_xy: np.ndarray) -> np.ndarray:
    """The unit direction out of the polyline at its first point: the slope there of a least-
    squares quadratic in arc length (a line for two or three points) through the given centres."""
    along = -cumulative_length(centres_xy)
    slope = np.polyfit(along, centres_xy, 1 if len(centres_xy) <= 3 else 2)[-2]
    return slope / max(float(np.linalg.norm(slope)), 1e-12)


def _reach(points_xy: np.ndarray, origin: np.ndarray, direction: np.ndarray, half_band_m: float) -> float:
    """How far beyond ``origin`` along ``direction`` the points within ``half_band_m`` of the
    line through it reach (0 if none does): a flat end seen along a tangent tilted by θ reaches
    r·sin θ farther at its corners than at the axis, so only the points near the axis count."""
    relative = points_xy - origin
    along = relative @ direction
    near = np.abs(relative @ np.array([-direction[1], direction[0]])) <= half_band_m
    return max(0.0, float(along[near].max())) if near.any() else 0.0


def from_sections(
    down: np.ndarray,
    down_section: np.ndarray,
    raw: np.ndarray,
    raw_section: np.ndarray,
    footprint_m: np.ndarray,
    radial: bool,
    method: str,
    camera_xy: np.ndarray,
    sampling_correction: bool = True,
    smoothing: int = 2,
) -> Skeleton | None:
    """The skeleton of sections numbered in order (−1: not in any); None if fewer than two.

    ``radial`` takes the boundaries as the nearest and farthest points from the box centre
    along each ray (the polar method); otherwise as the extremes across the local tangent.
    """
    size = max(down_section.max(), raw_section.max()) + 1
    seen_down = np.bincount(down_section[down_section >= 0], minlength=size) > 0
    occupied = np.nonzero(seen_down & (np.bincount(raw_section[raw_section >= 0], minlength=size) > 0))[0]
    if len(occupied) < 2:
        return None
    relabel = np.full(size, -1)
    relabel[occupied] = np.arange(len(occupied))
    n = len(occupied)
    d_keep = down_section >= 0
    d_sec = relabel[down_section[d_keep]]
    d_pts = down[d_keep][d_sec >= 0]
    d_sec = d_sec[d_sec >= 0]
    r_keep = raw_section >= 0
    r_sec = relabel[raw_section[r_keep]]
    r_ok = r_sec >= 0
    r_pts, r_fp, r_sec = raw[r_keep][r_ok], footprint_m[r_keep][r_ok], r_sec[r_ok]

    first, last = full_range(d_sec, n)
    if last - first < 1:
        return None
    head_raw, tail_raw = r_pts[r_sec <= first], r_pts[r_sec >= last]
    keep_d, keep_r = (d_sec >= first) & (d_sec <= last), (r_sec >= first) & (r_sec <= last)
    d_pts, d_sec = d_pts[keep_d], d_sec[keep_d] - first
    r_pts, r_fp, r_sec = r_pts[keep_r], r_fp[keep_r], r_sec[keep_r] - first
    n = last - first + 1

    centres = section_centres(d_pts, d_sec, n, smoothing)
    tangent = np.gradient(centres[:, :2], axis=0)
    if n >= 3:
        tangent[0], tangent[-1] = centres[2, :2] - centres[0, :2], centres[-1, :2] - centres[-3, :2]
    tangent /= np.maximum(np.linalg.norm(tangent, axis=1, keepdims=True), 1e-12)
    normal = np.column_stack([-tangent[:, 1], tangent[:, 0]])

    across = np.sum((r_pts[:, :2] - centres[r_sec, :2]) * normal[r_sec], axis=1)
    lo, hi = _group_extremes(np.linalg.norm(r_pts[:, :2], axis=1) if radial else across, r_sec, n)
    inner, outer = r_pts[lo], r_pts[hi]
    facing = np.where(np.sum((camera_xy - centres[:, :2]) * normal, axis=1) >= 0, 1.0, -1.0)
    ridge, widths = section_widths(across, r_pts[:, 2], r_sec, n, facing)
    # The section means lean towards the camera (its side is seen further down); the centre
    # line lies below the top ridge (see the module's docstring).
    centres[:, :2] = smooth_polyline(centres[:, :2] + ridge[:, None] * normal, smoothing)
    width = float(np.median(widths[1:-1] if n > 2 else widths))
    step = max(float(np.median(np.linalg.norm(np.diff(centres[:, :2], axis=0), axis=1))), 1e-9)

    # The end tangents come from a fit to the centres within about one width of each end
    # (three at least): the last sections' means wander sideways by a few millimetres, which
    # tilts the chord over two sections by up to 20° on the 98 mm pillow.
    count = int(min(n, max(3, np.ceil(width / step) + 1)))
    head, tail = _end_direction(centres[:count, :2]), _end_direction(centres[::-1][:count, :2])
    half_pixel = r_fp.mean() / 2 if sampling_correction else 0.0
    start, end = centres[0].copy(), centres[-1].copy()
    start[:2] += head * (_reach(head_raw[:, :2], centres[0, :2], head, width / 4) + half_pixel)
    end[:2] += tail * (_reach(tail_raw[:, :2], centres[-1, :2], tail, width / 4) + half_pixel)
    points = np.vstack([start, centres, end])
    return Skeleton(points=points, inner=inner, outer=outer, widths=widths, method=method)
