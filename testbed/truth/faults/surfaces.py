"""Control-surface faults: stuck surface and loss of effectiveness."""

from __future__ import annotations

import numpy as np

from testbed.fields import fail

from .base import FaultSpec, PhysicalFault, register

SURFACES = ("aileron", "elevator", "rudder")


@register
class SurfaceStuck(PhysicalFault):
    """The surface stays at ``magnitude`` [rad] while active, whatever the command.

    Without a magnitude it freezes where it is at the onset. The servo keeps tracking the
    command underneath, so the surface jumps back when an intermittent fault releases.
    """

    kind = "surface_stuck"
    targets = SURFACES
    unit = "rad"
    magnitude_optional = True
    shapes = ("step", "intermittent")
    description = "surface held at magnitude [rad] (or where it is at the onset)"

    @classmethod
    def validate(cls, spec: FaultSpec) -> None:
        super().validate(spec)
        if spec.magnitude is not None and abs(spec.magnitude) > 0.6:
            raise fail(spec, "magnitude", f"fault '{cls.kind}': |magnitude| must be <= 0.6 rad")

    def increments(self, t: np.ndarray) -> dict[str, np.ndarray]:
        s = self.spec.target
        out = {f"{s}_stuck": self.spec.active(t).astype(float)}
        if self.spec.magnitude is not None:
            out[f"{s}_stuck_rad"] = np.full(t.shape, self.spec.magnitude)
        return out

    def hold_hooks(self) -> dict[str, str]:
        if self.spec.magnitude is not None:
            return {}
        s = self.spec.target
        return {f"{s}_stuck_rad": f"fcs/{s}-pos-rad"}


@register
class SurfaceLoss(PhysicalFault):
    """Loss of effectiveness: the aerodynamics see ``(1 - magnitude)`` times the deflection."""

    kind = "surface_loss"
    targets = SURFACES
    unit = "loss fraction"
    magnitude_min = 0.0
    magnitude_max = 1.0
    description = "effective deflection scaled by (1 - magnitude)"

    def increments(self, t: np.ndarray) -> dict[str, np.ndarray]:
        return {f"{self.spec.target}_loss": self.spec.value(t)}
