"""The ``mujoco:`` scenario options: defaults, overrides, and the errors for bad ones."""

from __future__ import annotations

import re

import pytest

from leobt.backends.mujoco.options import MuJoCoOptionError, MuJoCoOptions, options_from_mapping


def test_defaults_and_overrides():
    assert options_from_mapping(None) == MuJoCoOptions()
    assert MuJoCoOptions().rod_contact == "box"
    options = options_from_mapping({"rod_contact": "round", "segments": 40, "finger_friction": 0.8}, dt=0.002)
    assert (options.rod_contact, options.segments, options.finger_friction, options.dt) == ("round", 40, 0.8, 0.002)


@pytest.mark.parametrize(
    ("mapping", "message"),
    [
        ({"rod_contact": "sphere"}, "'rod_contact' is 'sphere'; accepted: box, round"),
        ({"finger_contact": "soft"}, "'finger_contact' is 'soft'; accepted: box, round"),
        ({"rod_contakt": "box"}, "unknown mujoco option 'rod_contakt' (did you mean 'rod_contact'?)"),
        ({"integrator": "verlet"}, "accepted: discrete"),
        ({"dt": -0.001}, "'dt' must be positive"),
        ({"finger_friction": 0}, "'finger_friction' must be positive"),
        ({"contact_solref": [0.004]}, "must be like"),
    ],
)
def test_bad_options_are_refused_with_the_reason(mapping, message):
    with pytest.raises(MuJoCoOptionError, match=re.escape(message)):
        options_from_mapping(mapping)
