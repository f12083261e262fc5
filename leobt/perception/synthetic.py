"""A small pure-numpy depth renderer of rods on a table beside a box, for tests and the bench.

Simulators render their own frames; this one exists so that perception can be tested against
known shapes without one. It ray-casts, per pixel, the table plane z = 0 (the box floor is on
it too), the four box walls, and each rod: a cross-section (circle, ring or square) swept along
a centre-line polyline, built from segment cylinders or boxes with spheres at the joints and
flat end faces (a ring shows its hole only there), and solid blocks (gripper bodies pressing
or holding a rod). ``L515Noise`` then adds seeded depth noise,
dropout (random, and at grazing incidence) and flying pixels at depth edges, roughly as an
Intel RealSense L515 shows them at about a metre.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from leobt.catalog import WALL_THICKNESS_M, Box, CrossSection, Shape
from leobt.geometry.correspondence import cumulative_length
from leobt.perception.frame import DepthFrame


@dataclass(frozen=True)
class Rod:
    """A rod to render: its centre line (N, 3) in the box frame (m) and its cross-section."""

    centreline: np.ndarray
    section: CrossSection

    @property
    def length_m(self) -> float:
        return float(cumulative_length(self.centreline)[-1])


@dataclass(frozen=True)
class Block:
    """A solid box to render (a gripper's palm or finger, say): centre (3,), half extents (3,)
    along its own axes, turned by ``yaw_rad`` about z (box frame, m)."""

    centre: tuple[float, float, float]
    half_extents: tuple[float, float, float]
    yaw_rad: float = 0.0


@dataclass(frozen=True)
class L515Noise:
    """Depth noise and dropout: σ grows with depth and at grazing incidence; 0 means no return."""

    sigma_at_1m_m: float = 0.0012
    dropout: float = 0.01
    grazing_start_deg: float = 72.0
    grazing_end_deg: float = 86.0
    flying_pixel: float = 0.15
    edge_jump_m: float = 0.01


def top_view_camera(
    height_m: float = 1.1,
    size_px: tuple[int, int] = (640, 480),
    hfov_deg: float = 70.0,
    centre_xy_m: tuple[float, float] = (0.0, 0.0),
    yaw_deg: float = 0.0,
    tilt_deg: tuple[float, float] = (0.0, 0.0),
) -> tuple[np.ndarray, np.ndarray]:
    """K and T_box_camera of a camera looking down at the table (L515-like 70° field of view)."""
    width, height = size_px
    f = width / 2 / np.tan(np.radians(hfov_deg) / 2)
    K = np.array([[f, 0.0, (width - 1) / 2], [0.0, f, (height - 1) / 2], [0.0, 0.0, 1.0]])
    down = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]])
    T = np.eye(4)
    T[:3, :3] = _rot_z(np.radians(yaw_deg)) @ _rot_x(np.radians(tilt_deg[0])) @ _rot_y(np.radians(tilt_deg[1])) @ down
    T[:3, 3] = [centre_xy_m[0], centre_xy_m[1], height_m]
    return K, T


def _rot_x(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _rot_y(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _rot_z(a: float) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


# Centre lines of rods lying on the table (z = d/2), sampled every ``step_m``.


def resample(points: np.ndarray, step_m: float = 0.004) -> np.ndarray:
    """A polyline resampled at an even arc-length step (keeps both ends)."""
    along = cumulative_length(points)
    s = np.linspace(0.0, along[-1], max(2, int(np.ceil(along[-1] / step_m)) + 1))
    return np.column_stack([np.interp(s, along, points[:, k]) for k in range(points.shape[1])])


def straight_centreline(length_m: float, start_xy: tuple[float, float], heading_rad: float, z_m: float) -> np.ndarray:
    """A straight rod from ``start_xy`` along ``heading_rad``."""
    s = np.linspace(0.0, length_m, 2)
    xy = np.asarray(start_xy) + s[:, None] * np.array([np.cos(heading_rad), np.sin(heading_rad)])
    return resample(np.column_stack([xy, np.full(2, z_m)]))


def arc_centreline(length_m: float, radius_m: float, start_rad: float, z_m: float, centre_xy=(0.0, 0.0)) -> np.ndarray:
    """A circular arc of ``radius_m`` about ``centre_xy``, counter-clockwise from ``start_rad``."""
    phi = start_rad + np.linspace(0.0, length_m / radius_m, max(3, int(length_m / 0.004)))
    xy = np.asarray(centre_xy) + radius_m * np.column_stack([np.cos(phi), np.sin(phi)])
    return np.column_stack([xy, np.full(len(phi), z_m)])


def s_centreline(length_m: float, amplitude_m: float, centre_xy: tuple[float, float], heading_rad: float, z_m: float) -> np.ndarray:
    """One sine period y = A·sin(2πx/λ) (an S), λ chosen so the arc length is ``length_m``."""
    u = np.linspace(0.0, 1.0, 2000)

    def arc(wavelength: float) -> float:
        x = u * wavelength
        y = amplitude_m * np.sin(2 * np.pi * u)
        return float(cumulative_length(np.column_stack([x, y]))[-1])

    low, high = 1e-3, length_m
    for _ in range(60):
        mid = (low + high) / 2
        low, high = (mid, high) if arc(mid) < length_m else (low, mid)
    x = (u - 0.5) * high
    y = amplitude_m * np.sin(2 * np.pi * u)
    c, s = np.cos(heading_rad), np.sin(heading_rad)
    xy = np.column_stack([c * x - s * y, s * x + c * y]) + np.asarray(centre_xy)
    return resample(np.column_stack([xy, np.full(len(u), z_m)]))


def climb_along_wall(box: Box, width_m: float) -> np.ndarray:
    """An end that runs along the floor by the +x wall, then climbs along that wall onto its rim
    in the +x, +y corner (PUF-700 in 300x220x80 on MuJoCo): seen from above, a sliver of it
    beyond the wall ~10 mm out and 20-50 mm along the rim."""
    lx, ly = box.length_m / 2, box.width_m / 2
    floor = np.column_stack([np.full(50, lx - 0.03), np.linspace(-0.12, -0.02, 50), np.full(50, width_m / 2)])
    t = np.linspace(0, 1, 40)[1:]
    climb = np.column_stack([lx - 0.03 + 0.026 * t, -0.02 + (ly + 0.015) * t,
                             width_m / 2 + box.height_m * np.minimum(1.2 * t, 1)])
    return np.vstack([floor, climb])


def end_over_wall(box: Box, width_m: float, over_m: float = 0.012) -> np.ndarray:
    """A rod lying along the +y wall that runs into the +x wall and is bent up it, its end
    ``over_m`` beyond the wall's inner face above the rim (PUF-700 in 300x220x80 on MuJoCo,
    after a press: the end rises from x = 0 to 103 mm up at x = 155 mm)."""
    lx, ly = box.length_m / 2, box.width_m / 2
    x = np.linspace(-0.10, lx + over_m, 120)
    rise = np.clip((x + 0.04) / (lx + over_m + 0.04), 0, 1) ** 2
    return np.column_stack([x, np.full(len(x), ly - width_m / 2), width_m / 2 + (box.height_m + 0.01) * rise])


def drape_over_rim(path: np.ndarray, box: Box, width_m: float, ramp_m: float = 0.07, wall_m: float = WALL_THICKNESS_M) -> np.ndarray:
    """Give a planar centre line (N, 2|3) the heights of a rod lying on the floor and table and
    passing over the box wall where it leaves the box: it rises to h_B + d/2 over the wall."""
    path = resample(np.column_stack([path[:, :2], np.zeros(len(path))]), 0.003)
    inside = (np.abs(path[:, 0]) < box.length_m / 2 + wall_m) & (np.abs(path[:, 1]) < box.width_m / 2 + wall_m)
    along = cumulative_length(path)
    z = np.full(len(path), width_m / 2)
    for i in np.nonzero(inside[:-1] != inside[1:])[0]:
        # Flat at h_B + d/2 within two wall thicknesses of the crossing, ramps down either side.
        distance = np.maximum(np.abs(along - along[i]) - 2 * wall_m, 0.0)
        z = np.maximum(z, width_m / 2 + box.height_m * np.clip(1 - distance / ramp_m, 0, 1))
    path[:, 2] = z
    return path


# Ray casting.


def _pixel_rays(K: np.ndarray, T: np.ndarray, shape: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """Ray origin (3,) and per-pixel box-frame directions (H·W, 3) scaled so that the ray
    parameter is the camera-frame depth z."""
    h, w = shape
    u, v = np.meshgrid(np.arange(w, dtype=float), np.arange(h, dtype=float))
    cam = np.stack([(u - K[0, 2]) / K[0, 0], (v - K[1, 2]) / K[1, 1], np.ones_like(u)], axis=-1).reshape(-1, 3)
    return T[:3, 3].copy(), cam @ T[:3, :3].T


def _project_boxes(K: np.ndarray, T: np.ndarray, lo: np.ndarray, hi: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """Pixel bounds (n, 4) = u0, u1, v0, v1 (inclusive, clipped) of axis-aligned 3D boxes."""
    corners = np.stack([np.where(np.array(bits, dtype=bool), hi, lo) for bits in np.ndindex(2, 2, 2)], axis=1)
    inverse = np.linalg.inv(T)
    cam = corners @ inverse[:3, :3].T + inverse[:3, 3]
    z = np.maximum(cam[..., 2], 1e-6)
    u = K[0, 0] * cam[..., 0] / z + K[0, 2]
    v = K[1, 1] * cam[..., 1] / z + K[1, 2]
    h, w = shape
    bounds = np.stack([np.floor(u.min(1)), np.ceil(u.max(1)), np.floor(v.min(1)), np.ceil(v.max(1))], axis=1)
    bounds[:, :2] = np.clip(bounds[:, :2], 0, w - 1)
    bounds[:, 2:] = np.clip(bounds[:, 2:], 0, h - 1)
    return bounds.astype(int)


def _pairs(bounds: np.ndarray, width: int) -> tuple[np.ndarray, np.ndarray]:
    """(primitive index, pixel index) for every pixel in each primitive's pixel bounds."""
    nu = bounds[:, 1] - bounds[:, 0] + 1
    nv = bounds[:, 3] - bounds[:, 2] + 1
    counts = nu * nv
    prim = np.repeat(np.arange(len(bounds)), counts)
    local = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
    du, dv = local % nu[prim], local // nu[prim]
    return prim, (bounds[prim, 2] + dv) * width + bounds[prim, 0] + du


def _hit_cylinders(o, d, a, b, r):
    """Entry depth of rays (o, d rows) into finite open cylinders a→b of radius r; inf if missed."""
    axis = b - a
    length = np.linalg.norm(axis, axis=1)
    t = axis / length[:, None]
    w = o - a
    d_perp = d - np.sum(d * t, 1)[:, None] * t
    w_perp = w - np.sum(w * t, 1)[:, None] * t
    A = np.sum(d_perp * d_perp, 1)
    B = 2 * np.sum(w_perp * d_perp, 1)
    C = np.sum(w_perp * w_perp, 1) - r**2
    disc = B * B - 4 * A * C
    lam = (-B - np.sqrt(np.maximum(disc, 0))) / (2 * np.maximum(A, 1e-18))
    s = np.sum((w + lam[:, None] * d) * t, 1)
    ok = (disc >= 0) & (lam > 0) & (s >= 0) & (s <= length)
    return np.where(ok, lam, np.inf)


def _hit_spheres(o, d, c, r):
    """Entry depth of rays into spheres; inf if missed."""
    w = o - c
    A = np.sum(d * d, 1)
    B = 2 * np.sum(w * d, 1)
    C = np.sum(w * w, 1) - r**2
    disc = B * B - 4 * A * C
    lam = (-B - np.sqrt(np.maximum(disc, 0))) / (2 * A)
    return np.where((disc >= 0) & (lam > 0), lam, np.inf)


def _hit_disks(o, d, c, normal, r_out, r_in):
    """Depth of rays hitting flat annuli (r_in ≤ ρ ≤ r_out) centred at c; inf if missed."""
    denom = np.sum(d * normal, 1)
    lam = np.sum((c - o) * normal, 1) / np.where(np.abs(denom) < 1e-12, 1e-12, denom)
    rho = np.linalg.norm(o + lam[:, None] * d - c, axis=1)
    return np.where((lam > 0) & (rho <= r_out) & (rho >= r_in), lam, np.inf)


def _hit_oriented_boxes(o, d, centre, axes, half):
    """Entry depth of rays into boxes with rows of ``axes`` (n, 3, 3) and half extents (n, 3)."""
    local_o = np.einsum("nij,nj->ni", axes, o - centre)
    local_d = np.einsum("nij,nj->ni", axes, d)
    safe = np.where(np.abs(local_d) < 1e-12, 1e-12, local_d)
    t1, t2 = (-half - local_o) / safe, (half - local_o) / safe
    near = np.minimum(t1, t2).max(1)
    far = np.maximum(t1, t2).min(1)
    return np.where((near <= far) & (near > 0), near, np.inf)


def _cast(K, T, shape, origin, rays, depth: np.ndarray, lo: np.ndarray, hi: np.ndarray, hit) -> None:
    """Lower ``depth`` (flat) by ``hit(primitive, origins, directions)`` over the pixels that
    each primitive's bounding box [lo, hi] projects to."""
    prim, pix = _pairs(_project_boxes(K, T, lo, hi, shape), shape[1])
    np.minimum.at(depth, pix, hit(prim, np.broadcast_to(origin, (len(pix), 3)), rays[pix]))


def _rod_depth(rod: Rod, K, T, origin, rays, shape, depth: np.ndarray) -> None:
    """Lower ``depth`` (flat, H·W) wherever the rod is nearer than what is there."""
    line = np.asarray(rod.centreline, dtype=float)
    r = rod.section.width_m / 2
    a, b = line[:-1], line[1:]
    reach = r * np.sqrt(2) + 1e-3
    tangent = (b - a) / np.linalg.norm(b - a, axis=1)[:, None]
    seg_lo, seg_hi = np.minimum(a, b) - reach, np.maximum(a, b) + reach
    # Spheres fill the joints at bends; none within r of an end, which must stay flat.
    along = cumulative_length(line)
    joints = line[1:-1][(along[1:-1] >= r) & (along[1:-1] <= along[-1] - r)]
    view = (K, T, shape, origin, rays, depth)
    if rod.section.shape is Shape.SQUARE:
        side = np.cross(np.array([0.0, 0.0, 1.0]), tangent)
        side /= np.maximum(np.linalg.norm(side, axis=1)[:, None], 1e-12)
        axes = np.stack([tangent, side, np.cross(tangent, side)], axis=1)
        centre = (a + b) / 2
        half = np.column_stack([np.linalg.norm(b - a, axis=1) / 2 + 1e-4, np.full(len(a), r), np.full(len(a), r)])
        _cast(*view, seg_lo, seg_hi, lambda p, oo, dd: _hit_oriented_boxes(oo, dd, centre[p], axes[p], half[p]))
    else:
        _cast(*view, seg_lo, seg_hi, lambda p, oo, dd: _hit_cylinders(oo, dd, a[p], b[p], r))
        inner = rod.section.inner_m / 2 if rod.section.shape is Shape.RING else 0.0
        ends = np.array([line[0], line[-1]])
        normals = np.array([tangent[0], tangent[-1]])
        _cast(*view, ends - r, ends + r, lambda p, oo, dd: _hit_disks(oo, dd, ends[p], normals[p], r, inner))
    if len(joints):
        _cast(*view, joints - r, joints + r, lambda p, oo, dd: _hit_spheres(oo, dd, joints[p], r))


def _box_depth(box: Box, wall_m: float, K, T, origin, rays, shape, depth: np.ndarray) -> None:
    """Lower ``depth`` where the four walls (z from 0 to h_B, ``wall_m`` thick) are nearer."""
    l, w, h = box.length_m / 2, box.width_m / 2, box.height_m
    centre = np.array([[l + wall_m / 2, 0, h / 2], [-l - wall_m / 2, 0, h / 2], [0, w + wall_m / 2, h / 2], [0, -w - wall_m / 2, h / 2]])
    half = np.array([[wall_m / 2, w + wall_m, h / 2]] * 2 + [[l + wall_m, wall_m / 2, h / 2]] * 2)
    axes = np.broadcast_to(np.eye(3), (4, 3, 3))
    _cast(K, T, shape, origin, rays, depth, centre - half, centre + half,
          lambda p, oo, dd: _hit_oriented_boxes(oo, dd, centre[p], axes[p], half[p]))


def _block_depth(blocks: tuple[Block, ...], K, T, origin, rays, shape, depth: np.ndarray) -> None:
    """Lower ``depth`` where the blocks are nearer."""
    centre = np.array([b.centre for b in blocks], dtype=float)
    half = np.array([b.half_extents for b in blocks], dtype=float)
    axes = np.stack([_rot_z(b.yaw_rad).T for b in blocks])  # rows: the block's axes
    reach = np.linalg.norm(half, axis=1, keepdims=True)
    _cast(K, T, shape, origin, rays, depth, centre - reach, centre + reach,
          lambda p, oo, dd: _hit_oriented_boxes(oo, dd, centre[p], axes[p], half[p]))


def render(
    K: np.ndarray,
    T_box_camera: np.ndarray,
    shape: tuple[int, int],
    rods: list[Rod],
    box: Box | None = None,
    wall_m: float = WALL_THICKNESS_M,
    table_z_m: float = 0.0,
    noise: L515Noise | None = L515Noise(),
    seed: int = 0,
    blocks: tuple[Block, ...] = (),
) -> DepthFrame:
    """A depth frame of the table (z = ``table_z_m``), the box walls, the rods and the blocks."""
    origin, rays = _pixel_rays(K, T_box_camera, shape)
    with np.errstate(divide="ignore", invalid="ignore"):
        table = (table_z_m - origin[2]) / rays[:, 2]
    depth = np.where(table > 0, table, np.inf)
    if box is not None:
        _box_depth(box, wall_m, K, T_box_camera, origin, rays, shape, depth)
    for rod in rods:
        _rod_depth(rod, K, T_box_camera, origin, rays, shape, depth)
    if blocks:
        _block_depth(blocks, K, T_box_camera, origin, rays, shape, depth)
    image = depth.reshape(shape)
    image[~np.isfinite(image)] = 0.0
    if noise is not None:
        image = add_noise(image, K, noise, np.random.default_rng(seed))
    return DepthFrame(image, K, T_box_camera)


def add_noise(depth: np.ndarray, K: np.ndarray, noise: L515Noise, rng: np.random.Generator) -> np.ndarray:
    """L515-like corruption of an exact depth image (0 stays 0: no return)."""
    h, w = depth.shape
    u, v = np.meshgrid(np.arange(w, dtype=float), np.arange(h, dtype=float))
    ray = np.stack([(u - K[0, 2]) / K[0, 0], (v - K[1, 2]) / K[1, 1], np.ones_like(u)], axis=-1)
    points = depth[..., None] * ray
    du = np.gradient(points, axis=1)
    dv = np.gradient(points, axis=0)
    normal = np.cross(du, dv)
    normal /= np.maximum(np.linalg.norm(normal, axis=-1, keepdims=True), 1e-12)
    cos_inc = np.abs(np.sum(normal * ray, -1)) / np.linalg.norm(ray, axis=-1)
    incidence = np.degrees(np.arccos(np.clip(cos_inc, 0, 1)))
    sigma = noise.sigma_at_1m_m * depth * (1 + 0.5 * (1 / np.maximum(cos_inc, 0.2) - 1))
    noisy = depth + rng.normal(size=depth.shape) * sigma
    padded = np.pad(depth, 1, mode="edge")
    stack = np.stack([padded[1:-1, :-2], padded[1:-1, 2:], padded[:-2, 1:-1], padded[2:, 1:-1], depth])
    near, far = stack.min(0), stack.max(0)
    edge = (far - near > noise.edge_jump_m) & (near > 0)
    flying = edge & (rng.random(depth.shape) < noise.flying_pixel)
    noisy[flying] = near[flying] + rng.random(int(flying.sum())) * (far[flying] - near[flying])
    grazing = np.clip((incidence - noise.grazing_start_deg) / (noise.grazing_end_deg - noise.grazing_start_deg), 0, 1)
    drop = (rng.random(depth.shape) < noise.dropout) | ((rng.random(depth.shape) < grazing) & ~edge)
    noisy[drop | (depth <= 0)] = 0.0
    return noisy
