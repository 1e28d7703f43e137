"""The horizontal ladder as a dm_control Composer arena."""

from __future__ import annotations

import numpy as np
from dm_control import composer

from brachi.config.models import LadderSpec


class Ladder(composer.Arena):
    """Bars along x at the ladder's (y, z) axes; a floor at z = 0 to fall onto."""

    def _build(self, spec: LadderSpec, name: str = "ladder") -> None:
        super()._build(name=name)
        self._spec = spec
        root = self._mjcf_root
        root.compiler.angle = "radian"
        root.option.integrator = "implicitfast"
        root.visual.headlight.ambient = (0.4, 0.4, 0.4)
        root.visual.headlight.diffuse = (0.6, 0.6, 0.6)
        root.visual.quality.shadowsize = 2048
        getattr(root.visual, "global").offwidth = 1280
        getattr(root.visual, "global").offheight = 960
        root.asset.add("texture", name="grid", type="2d", builtin="checker", width=512,
                       height=512, rgb1=(0.2, 0.3, 0.4), rgb2=(0.1, 0.2, 0.3))
        root.asset.add("material", name="grid", texture="grid", texrepeat=(8, 8),
                       reflectance=0.1)
        axes = spec.axes
        ys, zs = [y for y, _ in axes], [z for _, z in axes]
        mid_y, top = (ys[0] + ys[-1]) / 2, max(zs)
        root.worldbody.add("geom", name="floor", type="plane", pos=(0, mid_y, 0),
                           size=(6, max(6.0, (ys[-1] - ys[0]) / 2 + 3), 0.1),
                           material="grid", contype=1, conaffinity=1)
        root.worldbody.add("light", name="sun", pos=(1.5, ys[0] + 0.4, 5.0),
                           dir=(-0.3, 0, -1), directional=True)
        half = spec.length / 2
        self.bars = []
        for i, (y, z) in enumerate(axes):
            colour = (0.85, 0.35, 0.1, 1) if i == spec.target else (0.7, 0.7, 0.72, 1)
            bar = root.worldbody.add(
                "geom", name=f"bar_{i}", type="capsule", size=(spec.radius,),
                fromto=(-half, y, z, half, y, z), rgba=colour,
                contype=0, conaffinity=1, friction=(0.6, 0.01, 0.001))
            self.bars.append(bar)
        # rails that carry the bars: out of the robot's way, for the eye only
        for x in (-half - 0.03, half + 0.03):
            root.worldbody.add(
                "geom", name=f"rail_{'l' if x < 0 else 'r'}", type="box",
                pos=(x, mid_y, top), size=(0.02, (ys[-1] - ys[0]) / 2 + 0.1, 0.03),
                rgba=(0.4, 0.4, 0.45, 1), contype=0, conaffinity=0)
        root.worldbody.add("camera", name="side", mode="fixed",
                           pos=(3.6, mid_y, top - 0.5), xyaxes=(0, 1, 0, -0.12, 0, 1))

    @property
    def spec(self) -> LadderSpec:
        return self._spec

    def bar_axis(self, index: int) -> np.ndarray:
        """(y, z) of bar `index`'s axis, m."""
        return np.array(self._spec.axes[index])
