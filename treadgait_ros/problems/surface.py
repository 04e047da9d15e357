"""What the feet walk on (treadmill or overground, at a speed in m/s) and the kinds of gait problem."""
from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

from treadgait_ros.errors import InputError


class SurfaceKind(StrEnum):
    """What the feet walk on: a belt moving posteriorly, or the fixed ground."""

    TREADMILL = "treadmill"
    OVERGROUND = "overground"

    @classmethod
    def parse(cls, value, what: str = "surface") -> SurfaceKind:
        """The kind named by value; InputError naming `what` and the kinds otherwise."""
        try:
            return cls(value)
        except ValueError:
            raise InputError(f"{what} must be " + " or ".join(f"'{k}'" for k in cls) + f", got {value!r}") from None


class ProblemKind(StrEnum):
    """Tracking the reference motion, or predicting gait from effort alone."""

    TRACKING = "tracking"
    PREDICTIVE = "predictive"


@dataclass(frozen=True)
class Surface:
    """What the feet walk on: 'treadmill' (belt moving posteriorly at `speed`) or
    'overground' (fixed ground, walking forward at `speed`); speed in m/s. Whether the speed
    is admissible is the request's business (planning.GaitService.surface)."""

    kind: SurfaceKind
    speed: float

    def __post_init__(self):
        object.__setattr__(self, "kind", SurfaceKind.parse(self.kind))

    @property
    def belt_velocity(self) -> float:
        """Velocity of the surface along ground x, m/s."""
        return -self.speed if self.kind == SurfaceKind.TREADMILL else 0.0

    @property
    def ground_speed(self) -> float:
        """Average forward speed of the centre of mass relative to the ground, m/s."""
        return self.speed if self.kind == SurfaceKind.OVERGROUND else 0.0
