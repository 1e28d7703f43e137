"""`brachi.sim.clearance` rules a contact out only where MuJoCo's collision detection finds
none: checked against MuJoCo itself on random poses of a hand-sized body at a bar and a floor."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from brachi.sim.clearance import Clearance

GEOMS = {  # name: the geom's MJCF, each of a kind the test bounds differently
    "palm": 'type="capsule" size="0.02 0.035"',
    "shin": 'type="cylinder" size="0.03 0.1" pos="0.1 0 -0.1" euler="0.3 0.2 0"',
    "head": 'type="sphere" size="0.07" pos="0 0.15 0"',
    "foot": 'type="box" size="0.05 0.09 0.02" pos="0 0 -0.2"',
}


def model_xml(geoms: list[str], margin: float = 0.0, extra: str = "",
              sensors: bool = True, sensed: str = "", option: str = "") -> str:
    body = "\n".join(f'<geom name="{g}" {GEOMS[g]} contype="1" conaffinity="0"/>' for g in geoms)
    sensed = "\n".join(f'<framepos objtype="geom" objname="{g}" {sensed}/>' for g in geoms) + \
        "\n" + "\n".join(f'<framezaxis objtype="geom" objname="{g}"/>' for g in geoms)
    return f"""<mujoco>{option}<worldbody>
      <geom name="floor" type="plane" size="5 5 .1" contype="1" conaffinity="1"/>
      <geom name="bar" type="capsule" fromto="-0.6 0 1 0.6 0 1" size="0.015" contype="0"
            conaffinity="1" margin="{margin}"/>
      <body name="hand"><freejoint/>{body}</body>{extra}
    </worldbody><sensor>{sensed if sensors else ""}</sensor></mujoco>"""


def poses(model: mujoco.MjModel, count: int, seed: int, spread: float = 0.3):
    """(sensor row, contacts, data) at random poses round the bar and above the floor."""
    data = mujoco.MjData(model)
    rng = np.random.default_rng(seed)
    for _ in range(count):
        data.qpos[:3] = (rng.uniform(-0.5, 0.5), rng.uniform(-spread, spread),
                         rng.choice([rng.uniform(0.85, 1.15), rng.uniform(-0.05, 0.3)]))
        quat = rng.normal(size=4)
        data.qpos[3:7] = quat / np.linalg.norm(quat)
        mujoco.mj_forward(model, data)
        yield data.sensordata.copy(), data.ncon, data


OVERRIDE = '<option o_margin="0.02"><flag override="enable"/></option>'


@pytest.mark.parametrize("margin, option", [(0.0, ""), (0.01, ""), (0.0, OVERRIDE)])
def test_a_contact_is_never_ruled_out(margin: float, option: str) -> None:
    model = mujoco.MjModel.from_xml_string(model_xml(list(GEOMS), margin, option=option))
    clearance = Clearance(model)
    assert clearance.usable, clearance.why
    seen = {True: 0, False: 0}
    for row, contacts, _ in poses(model, 3000, seed=1):
        clear = clearance.first_touch(row[None]) == 1
        assert not (contacts and clear)
        seen[clear] += 1
    assert seen[True] > 500 and seen[False] > 500  # both kinds of pose were tried


def test_a_capsule_at_a_bar_is_cleared_to_a_hair() -> None:
    """A capsule against a capsule bar is bounded exactly: a pose 0.01 mm off the bar is
    clear, one touching it is not."""
    model = mujoco.MjModel.from_xml_string(model_xml(["palm"]))
    clearance = Clearance(model)
    palm, bar, floor = (model.geom(n).id for n in ("palm", "bar", "floor"))
    near = 0
    for row, contacts, data in poses(model, 3000, seed=2, spread=0.1):
        gap = min(mujoco.mj_geomDistance(model, data, palm, g, 1.0, None) for g in (bar, floor))
        if abs(gap) < 0.05:
            near += 1
        if gap > 1e-5:
            assert clearance.first_touch(row[None]) == 1
        elif gap < 0:
            assert contacts and clearance.first_touch(row[None]) == 0
    assert near > 200


def test_sensors_in_any_order_give_the_same_answers() -> None:
    """Each geom's position and z axis side by side (not in two blocks) read the same."""
    side_by_side = "".join(f'<framepos objtype="geom" objname="{g}"/>'
                           f'<framezaxis objtype="geom" objname="{g}"/>' for g in GEOMS)
    interleaved = model_xml(list(GEOMS), sensors=False).replace(
        "<sensor></sensor>", f"<sensor>{side_by_side}</sensor>")
    blocks = mujoco.MjModel.from_xml_string(model_xml(list(GEOMS)))
    mixed = mujoco.MjModel.from_xml_string(interleaved)
    a, b = Clearance(blocks), Clearance(mixed)
    assert isinstance(a._pos, slice) and not isinstance(b._pos, slice)
    answers = {True: 0, False: 0}
    for (row, _, _), (other, _, _) in zip(poses(blocks, 500, seed=3), poses(mixed, 500, seed=3),
                                          strict=True):
        clear = a.first_touch(row[None]) == 1
        assert clear == (b.first_touch(other[None]) == 1)
        answers[clear] += 1
    assert answers[True] and answers[False]


def test_rows_are_read_up_to_the_first_touch() -> None:
    model = mujoco.MjModel.from_xml_string(model_xml(["palm"]))
    clearance = Clearance(model)
    data = mujoco.MjData(model)
    rows = []
    for z in np.linspace(0.8, 1.0, 21):  # the palm rises into the bar
        data.qpos[:7] = (0.0, 0.0, z, 1.0, 0.0, 0.0, 0.0)
        mujoco.mj_forward(model, data)
        rows.append((data.sensordata.copy(), data.ncon))
    first_contact = next(k for k, (_, n) in enumerate(rows) if n)
    found = clearance.first_touch(np.array([r for r, _ in rows]))
    assert found <= first_contact and found >= first_contact - 1
    assert clearance.first_touch(np.array([r for r, _ in rows[:found]])) == found
    assert clearance.first_touch(np.full((3, model.nsensordata), np.nan)) == 0
    assert clearance.first_touch(np.zeros((0, model.nsensordata))) == 0


@pytest.mark.parametrize("extra, sensors, sensed, why", [
    ('<body name="other" pos="1 1 1"><freejoint/><geom size="0.1" contype="1" '
     'conaffinity="1"/></body>', True, "", "may touch"),
    ("", False, "", "no position and z-axis sensors"),
    ("", True, 'cutoff="0.5"', "no position and z-axis sensors"),  # a clipped position
])
def test_a_model_the_test_cannot_vouch_for_is_refused(extra: str, sensors: bool, sensed: str,
                                                      why: str) -> None:
    model = mujoco.MjModel.from_xml_string(model_xml(["palm"], extra=extra, sensors=sensors,
                                                     sensed=sensed))
    clearance = Clearance(model)
    assert not clearance.usable and why in clearance.why


def test_explicit_pairs_are_refused() -> None:
    xml = model_xml(["palm"]).replace(
        "</sensor>", '</sensor><contact><pair geom1="palm" geom2="bar"/></contact>')
    clearance = Clearance(mujoco.MjModel.from_xml_string(xml))
    assert not clearance.usable and "explicit" in clearance.why
