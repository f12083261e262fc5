"""The built-in node types: py_trees composites and decorators, the loop, subtrees, and the
paper's primitives, movements and planner steps (the classes live in leobt.behaviors)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import py_trees
from py_trees.behaviour import Behaviour
from py_trees.common import ParallelPolicy

from leobt.backends.base import Capability
from leobt.behaviors.conditions import EConverged, NothingOutsideBox, PlacesObjectEnd
from leobt.behaviors.cycle import NextCycle
from leobt.behaviors.gripper import Gripper
from leobt.behaviors.hold import HoldForSet
from leobt.behaviors.loop import LoopUntil
from leobt.behaviors.motion import Approach, Fix, Hover, Leave, Reset
from leobt.behaviors.observe import BuildTemplate, ObjectAtRest, Observe
from leobt.behaviors.recover import Recover
from leobt.behaviors.references import FixAtHeld, PlanReferences
from leobt.behaviors.roles import ActiveIsNearest, ChooseActiveArm, SwapRoles
from leobt.behaviors.room import AssistantClearOf
from leobt.behaviors.settle import ObjectLiesFlat, PlanPress
from leobt.behaviors.timeout import Timeout
from leobt.errors import did_you_mean
from leobt.tree.params import Param
from leobt.tree.registry import NodeType, register
from leobt.tree.spec import NodeSpec

ARM = Param("arm", "choice", "which arm: the active r, the assistant r̄, or a fixed one", choices=("active", "assistant", "left", "right"))
TARGETS = ("grasp", "place", "fix", "press")
TARGET = Param("target", "choice", "the reference point: grasp p^G, place p^L, fix p^F, or a last press (plan_press)", choices=TARGETS)
DELTA_H = Param("delta_h_m", "number", "Δh: Hover's height above the reference", 0.08, minimum=0.0, exclusive_minimum=True, maximum=0.5, unit="m")
DELTA_F = Param("delta_f_m", "number", "Δf: Fix's height above z* (the object's surface, less a press)", 0.012, minimum=-0.1, maximum=0.2, unit="m")
RISE = Param(
    "rise", "choice", "Leave: always up to z(t0), or only from below the box's rim (below_rim: a grasp on a tail "
    "in the air stays put; lifting it would lever a stiff rod's packed part out)", "always",
    choices=("always", "below_rim"),
)
DEPTH = Param(
    "depth_m", "number", "Approach: how much below z* to go where the object is in the air (never below a centre "
    "line on the floor, d_O/2, or near a wall on the rim): the jaws enclose a tail whose z* reads high", 0.0,
    minimum=0.0, maximum=0.05, unit="m",
)
ROUTE = Param(
    "route", "choice", "Hover: follow the curve at Δh (the paper's follow mode), or go over it: up to z(t0), across, "
    "down to Δh above the reference (the assistant's way to p^F: the carried object no longer lies where it was seen)",
    "follow", choices=("follow", "over"),
)
PRIMITIVES = ("hover", "approach", "fix", "leave", "reset")
TARGETED = ("hover", "approach", "fix")

MOTION = frozenset({Capability.MOTION})
GRIPPER = frozenset({Capability.GRIPPER})


def _leaf(cls: type) -> Any:
    """The builder of a leaf: the class with the node's name, remapping and parameters."""

    def build(spec: NodeSpec, children: list[Behaviour]) -> Behaviour:
        return cls(name=spec.name, remap=spec.remap, **spec.params)

    return build


def _targeted(name: str):
    return lambda params: f"{name}-{params['target']}"


# -- composites and decorators ---------------------------------------------------------------

register(NodeType(
    "sequence", "composite", "Tick children in order; FAILURE at the first that fails, SUCCESS when all succeed.",
    (Param("memory", "boolean", "resume at the RUNNING child (true) or re-tick from the first each tick (false)", True),),
    lambda spec, children: py_trees.composites.Sequence(name=spec.name, memory=spec.params["memory"], children=children),
))
register(NodeType(
    "selector", "composite", "Tick children in order until one does not fail (a fallback); FAILURE if all fail.",
    (Param("memory", "boolean", "resume at the RUNNING child (true) or re-check higher priorities each tick (false)", False),),
    lambda spec, children: py_trees.composites.Selector(name=spec.name, memory=spec.params["memory"], children=children),
))


def _parallel_rules(params: Mapping[str, Any], child_names: list[str]) -> list[str]:
    selected = params["selected"]
    if params["policy"] == "selected" and not selected:
        return ["policy 'selected' needs 'selected': the names of the children that must succeed"]
    if params["policy"] != "selected" and selected:
        return [f"'selected' only applies to policy 'selected', not {params['policy']!r}"]
    return [
        f"selected child {name!r} is not a child here{did_you_mean(name, child_names)}; children: {', '.join(child_names)}"
        for name in selected
        if name not in child_names
    ]


def _build_parallel(spec: NodeSpec, children: list[Behaviour]) -> Behaviour:
    params = spec.params
    if params["policy"] == "all":
        policy = ParallelPolicy.SuccessOnAll(synchronise=params["synchronise"])
    elif params["policy"] == "one":
        policy = ParallelPolicy.SuccessOnOne()
    else:
        chosen = [child for child in children if child.name in params["selected"]]
        policy = ParallelPolicy.SuccessOnSelected(children=chosen, synchronise=params["synchronise"])
    return py_trees.composites.Parallel(name=spec.name, policy=policy, children=children)


register(NodeType(
    "parallel", "composite", "Tick every child each tick; the policy says when it succeeds, any failure fails it.",
    (
        Param("policy", "choice", "succeed when all, one, or the selected children succeed", "all", choices=("all", "one", "selected")),
        Param("synchronise", "boolean", "do not re-tick children that already succeeded (policies all and selected)", True),
        Param("selected", "names", "policy 'selected': names of the children that must succeed", []),
    ),
    _build_parallel,
    rules=_parallel_rules,
))
def _recover_rules(params: Mapping[str, Any], child_names: list[str]) -> list[str]:
    if len(child_names) != 2:
        return [f"recover needs two children, the attempt and its recovery, not {len(child_names)}"]
    return []


register(NodeType(
    "recover", "composite",
    "Children [attempt, recovery]: run the attempt; after each failure run the recovery, then the attempt again; "
    "FAILURE when the recovery fails or after `attempts` failed tries (with the last try's reason).",
    (Param("attempts", "integer", "how many tries of the attempt, the first included", 3, minimum=1, maximum=1000),),
    lambda spec, children: Recover(name=spec.name, attempt=children[0], recovery=children[1], attempts=spec.params["attempts"]),
    rules=_recover_rules,
))
register(NodeType(
    "retry", "decorator", "Re-run a failing child: FAILURE only after `attempts` failures.",
    (Param("attempts", "integer", "how many failures end the retrying", 3, minimum=1, maximum=1000),),
    lambda spec, children: py_trees.decorators.Retry(name=spec.name, child=children[0], num_failures=spec.params["attempts"]),
))
register(NodeType(
    "repeat", "decorator", "Run the child again after each success: SUCCESS after `times` successes, FAILURE at the first failure.",
    (Param("times", "integer", "how many successes end the repetition", 2, minimum=1, maximum=100000),),
    lambda spec, children: py_trees.decorators.Repeat(name=spec.name, child=children[0], num_success=spec.params["times"]),
))
register(NodeType(
    "timeout", "decorator", "FAILURE (halting the child) if it still runs after `seconds` on the backend's clock.",
    (Param("seconds", "number", "the time limit, simulated or real", minimum=0.0, exclusive_minimum=True, unit="s"),),
    lambda spec, children: Timeout(name=spec.name, child=children[0], seconds=spec.params["seconds"]),
))
register(NodeType(
    "inverter", "decorator", "SUCCESS ↔ FAILURE; RUNNING stays RUNNING.",
    (),
    lambda spec, children: py_trees.decorators.Inverter(name=spec.name, child=children[0]),
))
register(NodeType(
    "loop_until", "loop", "Check `condition`, run `child` if it fails, repeat; SUCCESS once the condition holds.",
    (Param("max_iterations", "integer", "FAILURE after this many runs of the child without the condition", 100, minimum=1, maximum=100000),),
    lambda spec, children: LoopUntil(name=spec.name, condition=children[0], body=children[1], max_iterations=spec.params["max_iterations"]),
))
register(NodeType(
    "subtree", "subtree", "Include the root of another tree file (path relative to this file) in place of this node.",
    (),
    None,
))
register(NodeType("success", "action", "Always SUCCESS.", (), lambda spec, children: py_trees.behaviours.Success(name=spec.name)))
register(NodeType("failure", "action", "Always FAILURE.", (), lambda spec, children: py_trees.behaviours.Failure(name=spec.name)))

# -- primitives ---------------------------------------------------------------------------

ROLE_KEYS = ("/active", "/assistant")
HOLD = Param("hold", "boolean", "with Close: a grasp, failing if the jaws closed on nothing (else Close just closes)", False)
for close in (False, True):
    register(NodeType(
        "close" if close else "open", "action",
        f"Gripper primitive {'Close (with hold: grasp what lies between the jaws, or fail)' if close else 'Open: release the object'}.",
        (ARM, HOLD) if close else (ARM,),
        lambda spec, children, close=close: Gripper(name=spec.name, remap=spec.remap, close=close, **spec.params),
        keys=ROLE_KEYS,
        needs=GRIPPER,
    ))
register(NodeType(
    "hover", "action", "Hover: Δh above a reference, following the object's curve P^O (grasp) or the template (place, fix).",
    (ARM, TARGET, DELTA_H, ROUTE), _leaf(Hover), keys=tuple(Hover.KEYS), needs=MOTION, label=_targeted("hover"),
))
register(NodeType(
    "approach", "action", "Approach: down to z*, the object's centre line at the reference, at the current x, y.",
    (ARM, TARGET, DEPTH), _leaf(Approach), keys=tuple(Approach.KEYS), needs=MOTION, label=_targeted("approach"),
))
register(NodeType(
    "fix", "action", "Fix: down to the object's surface z* + Δf, pressing it into the box.",
    (ARM, TARGET, DELTA_F), _leaf(Fix), keys=tuple(Fix.KEYS), needs=MOTION, label=_targeted("fix"),
))
register(NodeType(
    "leave", "action", "Leave: back up to the initial height z(t0) at the current x, y (optionally only from below the rim).",
    (ARM, RISE), _leaf(Leave), keys=tuple(Leave.KEYS), needs=MOTION,
))
register(NodeType(
    "reset", "action", "Reset: back to the initial pose x(t0) (up, across, down), out of the camera's view; empty jaws turn back to the home θ, unwinding the carries' turns.",
    (ARM,), _leaf(Reset), keys=tuple(Reset.KEYS), needs=MOTION,
))

# -- the movement m(R, G, A) -----------------------------------------------------------------

PRIMITIVE_CLASSES = {"hover": Hover, "approach": Approach, "fix": Fix, "leave": Leave, "reset": Reset}


def _movement_rules(params: Mapping[str, Any], child_names: list[str]) -> list[str]:
    primitive, target = params["primitive"], params["target"]
    if primitive in TARGETED and target is None:
        return [f"primitive {primitive!r} needs a 'target' (grasp, place or fix)"]
    if primitive not in TARGETED and target is not None:
        return [f"primitive {primitive!r} takes no 'target' (only {', '.join(TARGETED)} do)"]
    return []


def _build_movement(spec: NodeSpec, children: list[Behaviour]) -> Behaviour:
    """m(R, G, A): the gripper primitive, then the end-effector primitive, by one arm."""
    params, remap = spec.params, spec.remap
    steps: list[Behaviour] = []
    if params["gripper"] != "keep":
        close = params["gripper"] == "close"
        steps.append(Gripper(name=params["gripper"], arm=params["arm"], close=close, hold=close and params["hold"], remap=remap))
    primitive = params["primitive"]
    options: dict[str, Any] = {"arm": params["arm"]}
    if primitive in TARGETED:
        options["target"] = params["target"]
    if primitive == "hover":
        options["delta_h_m"] = params["delta_h_m"]
        options["route"] = params["route"]
    if primitive == "leave":
        options["rise"] = params["rise"]
    if primitive == "fix":
        options["delta_f_m"] = params["delta_f_m"]
    if primitive == "approach":
        options["depth_m"] = params["depth_m"]
    steps.append(PRIMITIVE_CLASSES[primitive](name=primitive, remap=remap, **options))
    return py_trees.composites.Sequence(name=spec.name, memory=True, children=steps)


def _movement_capabilities(params: Mapping[str, Any]) -> frozenset[Capability]:
    return MOTION if params["gripper"] == "keep" else MOTION | GRIPPER


register(NodeType(
    "movement", "action", "m(R, G, A): arm R performs gripper primitive G, then end-effector primitive A.",
    (
        ARM,
        Param("gripper", "choice", "G: the gripper primitive first (keep: leave the gripper as it is)", choices=("open", "close", "keep")),
        Param("primitive", "choice", "A: the end-effector primitive", choices=PRIMITIVES),
        Param("target", "choice", "the reference point of hover, approach and fix", None, choices=TARGETS, nullable=True),
        HOLD,
        DELTA_H,
        DELTA_F,
        DEPTH,
        RISE,
        ROUTE,
    ),
    _build_movement,
    keys=tuple(Hover.KEYS),
    needs=MOTION | GRIPPER,
    narrow=_movement_capabilities,
    rules=_movement_rules,
    label=lambda params: f"{params['primitive']}-{params['target']}" if params["target"] else params["primitive"],
))

# -- the planner's steps -------------------------------------------------------------------

register(NodeType(
    "build_template", "action", "P*: the Spiral template of the scenario's object in its box (Algorithm 1).",
    (
        Param("points", "integer", "M, the number of template points", 150, minimum=2, maximum=5000),
        Param("use_perceived_length", "boolean", "use the length l_O measured by the last observe instead of the catalog's", False),
    ),
    _leaf(BuildTemplate), keys=tuple(BuildTemplate.KEYS),
))
register(NodeType(
    "observe", "action", "Capture a top-view frame, perceive P and P^O, update the hybrid model and append e to the history.",
    (
        Param("history", "choice", "append e to the history (a new cycle's look), or replace the last entry (a look again within a cycle, after the object moved)", "append", choices=("append", "replace")),
    ),
    _leaf(Observe), keys=tuple(Observe.KEYS), needs=frozenset({Capability.CAMERA}),
))
register(NodeType(
    "object_at_rest", "condition", "SUCCESS when two frames a short time apart see P^O in the same place; FAILURE naming how far it moved.",
    (
        Param("interval_s", "number", "time between the two frames (backend clock)", 0.5, minimum=0.0, maximum=10.0, unit="s"),
        Param("tolerance_m", "number", "largest shift of P^O between the frames still counted as at rest (the median distance between the two centre lines: a skeleton's ends are perception's noisiest points); a short part outside, a stub or less than a stub's reach of skeleton, whose axis swings with the noise, is also at rest when the centroid of its points moved at most half of it", 0.003, minimum=0.0, exclusive_minimum=True, maximum=0.1, unit="m"),
    ),
    _leaf(ObjectAtRest), keys=tuple(ObjectAtRest.KEYS), needs=frozenset({Capability.CAMERA}),
))
register(NodeType(
    "choose_active_arm", "action", "Write the arm nearer to P^O to /nearest; on the first call also set /active and /assistant.",
    (), _leaf(ChooseActiveArm), keys=tuple(ChooseActiveArm.KEYS),
))
register(NodeType(
    "active_is_nearest", "condition", "SUCCESS when the active arm is the one nearer to P^O (no change of roles needed).",
    (), _leaf(ActiveIsNearest), keys=tuple(ActiveIsNearest.KEYS),
))
register(NodeType(
    "assistant_clear_of", "condition", "SUCCESS when the assistant is lifted, or presses at least two gripper radii from the reference target, so the active arm can come straight down there; FAILURE naming how close it presses.",
    (TARGET,), _leaf(AssistantClearOf), keys=tuple(AssistantClearOf.KEYS),
))
register(NodeType(
    "swap_roles", "action", "Swap the roles: the assistant r̄ becomes the active arm r, and r the assistant.",
    (), _leaf(SwapRoles), keys=tuple(SwapRoles.KEYS),
))
register(NodeType(
    "plan_references", "action", "Plan p^L, p^G, p^F and their poses x* for the active arm (reference point generator).",
    (
        Param("placing_offset_m", "number", "δ_l: distance of p^L from the box's j_B axis", 0.05, minimum=0.0, maximum=1.0, unit="m"),
        Param("fixing_distance_m", "number", "δ_f: distance of p^F from p^L (at least two gripper radii, Backend.gripper_size_m, so the grippers do not meet)", 0.10, minimum=0.0, exclusive_minimum=True, maximum=1.0, unit="m"),
        Param("min_advance_m", "number", "least arc length past the packed part for p^L", 0.15, minimum=0.0, maximum=2.0, unit="m"),
        Param("wall_clearance_m", "number", "room between the placing gripper's footprint (at its yaw) and the walls: p^L's pose is inset by it (a bent stiff rod pushes the held gripper 4-7 mm outwards)", 0.012, minimum=0.0, maximum=0.2, unit="m"),
        Param("end_margin_m", "number", "the last cycle grasps and places the object this far from its end", 0.03, minimum=0.0, maximum=0.5, unit="m"),
        Param("finger_thickness_m", "number", "a finger's thickness: its outer face is d_O/2 + this from the held centre line", 0.008, minimum=0.0, maximum=0.1, unit="m"),
        Param("jaw_length_m", "number", "the jaws' length along the held object (the footprint turned by the gripper's yaw)", 0.03, minimum=0.0, maximum=0.3, unit="m"),
        Param("fixing_reach_m", "number", "p^F by the lever: the placed point farthest from p^L within this distance (≤ δ_f, the default: the paper's p^F, δ_f from p^L)", 0.0, minimum=0.0, maximum=1.0, unit="m"),
        Param("jaw_spare_m", "number", "what the open jaws leave beside the object on each side, (opening − d_O)/2 (the simulated grippers open to d_O + 20 mm): a grasp whose open fingers would land on a wall slides across the object, away from it, by up to this less 2 mm", 0.010, minimum=0.0, maximum=0.1, unit="m"),
        Param("clear_packed_turns", "boolean", "p^L moved across, by up to a finger's thickness + 2 mm, off a packed turn beside it, so the outer finger does not stand on it: for an object whose material relaxes in every cycle; for an elastic one only in its end cycle and when the jaws hold part of a turn (an elastic rod springs back to its own shape: moved inwards on a straight its end swung back out onto the turn beside it, and in session 8 every elastic p^L moved bulged the rod onto the outer turn)", False),
        Param("overbend_end", "boolean", "for an object whose material relaxes: the end cycle's p^L moved towards the centre of its semicircle by d_O/2 (less if the jaws would not fit inside the turn; not on a straight, nor on the outer loop against a wall, which stops the spring-back), so that the end, let go, springs back onto the template instead of onto the turn beside it", False),
    ),
    _leaf(PlanReferences), keys=tuple(PlanReferences.KEYS),
))
register(NodeType(
    "places_object_end", "condition", "SUCCESS when this cycle's p^L places the object's end (the last cycle); FAILURE before plan_references.",
    (), _leaf(PlacesObjectEnd), keys=tuple(PlacesObjectEnd.KEYS),
))
register(NodeType(
    "hold_for_set", "action", "Keep what the arms hold for time_constants relaxation times of the object's material (the backend's clock), so a relaxing foam takes its set before it is let go; SUCCESS at once for a material that does not relax.",
    (Param("time_constants", "number", "how long to hold, in the material's relaxation times τ (its bending moment relaxes by f·(1 − e^−n))", 3.0, minimum=0.0, maximum=20.0),),
    _leaf(HoldForSet), keys=tuple(HoldForSet.KEYS),
))
register(NodeType(
    "fix_at_held", "action", "Move p^F, when it lies ahead of p^L, with the active arm's jaws to where they really hold the placed object (a no-op on a stiff arm at p^L); FAILURE before plan_references.",
    (), _leaf(FixAtHeld), keys=tuple(FixAtHeld.KEYS),
))
register(NodeType(
    "nothing_outside_box", "condition", "SUCCESS when the last observation sees no object left outside the box.",
    (Param("max_outside_m", "number", "skeleton length outside the box still counted as nothing", 0.01, minimum=0.0, maximum=1.0, unit="m"),),
    _leaf(NothingOutsideBox), keys=tuple(NothingOutsideBox.KEYS),
))
register(NodeType(
    "object_lies_flat", "condition", "SUCCESS when no part of the packed object stands more than tolerance_m above its one layer (the last observation).",
    (Param("tolerance_m", "number", "how far the packed object may stand above its layer (its top d_O above the floor)", 0.012, minimum=0.0, maximum=0.2, unit="m"),), _leaf(ObjectLiesFlat), keys=tuple(ObjectLiesFlat.KEYS),
))
register(NodeType(
    "plan_press", "action", "Plan a last press (target: press): above the most raised place of the packed object (on its crest when more than d_O/4 off it, before and after the wall inset), at its layer's height, closed jaws across the template, clear of the assistant still pressing (a place whose press, inset from a wall, would come down closer than two gripper radii to it gives way to the next most raised); FAILURE without such a place.",
    (), _leaf(PlanPress), keys=tuple(PlanPress.KEYS),
))
register(NodeType(
    "e_converged", "condition", "SUCCESS when the last shape difference e is within tolerance of e* (d_O/2; 1.148·d_O/2 for a square section).",
    (Param("tolerance", "number", "allowed |e − e*| as a fraction of e*", 0.25, minimum=0.0, exclusive_minimum=True, maximum=10.0),),
    _leaf(EConverged), keys=tuple(EConverged.KEYS),
))
register(NodeType(
    "next_cycle", "action", "Count the cycle in /cycle; FAILURE once it would exceed max_cycles.",
    (Param("max_cycles", "integer", "the most cycles a run may take", 8, minimum=1, maximum=1000),),
    _leaf(NextCycle), keys=tuple(NextCycle.KEYS),
))
