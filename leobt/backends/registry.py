"""Backends by name: the built-in ones and any a package registers as an entry point.

A third-party backend (another simulator, another robot) registers a factory under the entry
point group ``leobt.backends``; nothing in behaviors or trees changes. A factory is called as
``factory(scenario, **options)`` and returns an object satisfying :class:`Backend`.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from importlib.metadata import entry_points
from typing import Any

from leobt.backends.base import Backend, Capability
from leobt.errors import LeobtError, did_you_mean
from leobt.scenario import Scenario

BUILTIN_BACKENDS: dict[str, str] = {
    "pybullet": "leobt.backends.pybullet.backend:PyBulletBackend",
    "mujoco": "leobt.backends.mujoco.backend:MuJoCoBackend",
    "ur_rtde": "leobt.backends.ur_rtde.backend:URRTDEBackend",
}

# Capabilities declared without starting an engine, so trees are checked before anything runs.
BUILTIN_CAPABILITIES: dict[str, frozenset[Capability]] = {
    "pybullet": frozenset(Capability),
    "mujoco": frozenset(Capability),
    "ur_rtde": frozenset({Capability.MOTION, Capability.GRIPPER, Capability.CAMERA}),
}

# The pip extra that brings each built-in backend's engine, named when its import fails.
BUILTIN_EXTRAS: dict[str, str] = {"ur_rtde": "robot"}

DEFAULT_SIMULATOR = "mujoco"
"""The engine a run, a bench and a dry run's twin take without ``--backend``: the one the
paper's experiment packs on (docs/bench/mujoco.md; PyBullet's figures: docs/bench/pybullet.md)."""


class BackendError(LeobtError):
    """An unknown backend, or one that cannot start (a missing extra, no robot)."""


def backend_names() -> list[str]:
    """Every backend name that can be asked for."""
    return sorted(set(BUILTIN_BACKENDS) | {ep.name for ep in entry_points(group="leobt.backends")})


def _factory(name: str) -> Callable[..., Backend]:
    target = BUILTIN_BACKENDS.get(name)
    if target is None:
        found = [ep for ep in entry_points(group="leobt.backends") if ep.name == name]
        if not found:
            raise BackendError(
                f"unknown backend {name!r}{did_you_mean(name, backend_names())}; "
                f"available: {', '.join(backend_names())}"
            )
        return found[0].load()
    module_name, _, attribute = target.partition(":")
    try:
        module = importlib.import_module(module_name)
    except ImportError as error:
        extra = BUILTIN_EXTRAS.get(name)
        hint = f" (install it with: pip install 'leobt[{extra}]')" if extra else ""
        raise BackendError(f"backend {name!r} cannot be loaded: {error}{hint}") from None
    return getattr(module, attribute)


def backend_capabilities(name: str) -> frozenset[Capability]:
    """What a backend declares it can do, without starting it."""
    if name in BUILTIN_CAPABILITIES:
        return BUILTIN_CAPABILITIES[name]
    return frozenset(getattr(_factory(name), "capabilities"))


def create_backend(name: str, scenario: Scenario, **options: Any) -> Backend:
    """Start the backend called ``name`` on a scenario (options: gui, seed, … per backend)."""
    return _factory(name)(scenario, **options)
