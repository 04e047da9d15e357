"""Which parts of a gait model are left, right and central, and which contacts are feet.

Read from names: a coordinate or muscle ending in `_l` pairs with the one ending in `_r`;
a contact belongs to the foot of its sphere's body suffix; the heel contact is the one whose
sphere name contains 'heel'.
"""
from __future__ import annotations

from dataclasses import dataclass

from treadgait_ros.errors import InputError, ModelError

SIDES = ("r", "l")


@dataclass(frozen=True)
class GaitStructure:
    """Pairs (left, right) and unpaired names; contact indices per foot ('r', 'l')."""

    coordinate_pairs: tuple[tuple[str, str], ...]
    central_coordinates: tuple[str, ...]
    muscle_pairs: tuple[tuple[str, str], ...]
    foot_contacts: dict
    heel_contacts: dict
    forward_coordinate: str

    def mirror(self, name: str) -> str:
        """The contralateral name of a coordinate or muscle (itself when central)."""
        for left, right in self.coordinate_pairs + self.muscle_pairs:
            if name == left:
                return right
            if name == right:
                return left
        return name


def _pairs(names: list[str], what: str) -> tuple[tuple[tuple[str, str], ...], tuple[str, ...]]:
    pairs, central = [], []
    for n in names:
        if n.endswith("_l"):
            partner = n[:-2] + "_r"
            if partner not in names:
                raise ModelError(f"{what} {n!r} has no right-side partner {partner!r}")
            pairs.append((n, partner))
        elif n.endswith("_r"):
            if n[:-2] + "_l" not in names:
                raise ModelError(f"{what} {n!r} has no left-side partner {n[:-2] + '_l'!r}")
        else:
            central.append(n)
    return tuple(pairs), tuple(central)


def check_bilateral_compliance(muscle_names, compliant) -> None:
    """InputError unless each left / right muscle pair has compliant tendons on both sides or
    neither (a half cycle's bilateral periodicity maps one side's tendon force onto the other's)."""
    compliant = set(compliant)
    for left, right in _pairs(list(muscle_names), "muscle")[0]:
        if (left in compliant) != (right in compliant):
            raise InputError(f"bilateral periodicity needs both or neither of {left} and {right} "
                             f"compliant (compliant: {sorted(compliant)})")


def gait_structure(model) -> GaitStructure:
    """The structure of a bilateral gait model; ModelError when it is not one."""
    coord_pairs, central = _pairs(model.coordinate_names, "coordinate")
    muscle_pairs, unpaired = _pairs(model.muscle_names, "muscle")
    if unpaired:
        raise ModelError(f"muscles without a side suffix (_l/_r): {list(unpaired)}")
    spheres = {s.name: s for s in model.spec.spheres}
    feet = {side: [] for side in SIDES}
    heels = {}
    for i, contact in enumerate(model.spec.contacts):
        sphere = spheres[contact.sphere]
        side = sphere.frame[-1] if sphere.frame[-2:] in ("_r", "_l") else None
        if side is None:
            raise ModelError(f"contact {contact.name!r}: its sphere's body {sphere.frame!r} "
                             f"has no side suffix (_l/_r)")
        feet[side].append(i)
        if "heel" in sphere.name.lower():
            heels[side] = i
    for side in SIDES:
        if not feet[side]:
            raise ModelError(f"model {model.name!r} has no contact on the {side} foot")
        if side not in heels:
            raise ModelError(f"model {model.name!r}: no heel contact (sphere named '*heel*') on the {side} foot")
    forward = [c.name for c in model.spec.joints[0].coordinates if c.kind == "translational"]
    if not forward:
        raise ModelError(f"model {model.name!r}: its first joint has no translation to walk along")
    return GaitStructure(coord_pairs, central, muscle_pairs,
                         {k: tuple(v) for k, v in feet.items()}, heels, forward[0])
