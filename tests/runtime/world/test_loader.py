"""World files: the shipped worlds load, and every mistake is refused at its file:line:col."""

from __future__ import annotations

import pytest

from compiler.errors import PomdpcError
from compiler.yaml_lines import parse_yaml
from runtime.world import load_world, parse_world
from runtime.world.loader import WORLD_EXAMPLE
from tests.conftest import PROJECT

WORLDS = PROJECT / "scenarios" / "worlds"
ROCK = "{class: rock, size: [0.06, 0.05, 0.04], on: table, at: [0.5, 0.0]}"


def one_object(fields: str) -> str:
    return WORLD_EXAMPLE + f'objects: {{"R": {{class: rock, {fields}}}}}\n'


def test_default_world_has_what_the_contract_lists():
    world = load_world(WORLDS / "rocks.yaml")
    assert world.name == "rocks"
    assert sorted(world.surfaces) == ["shelf", "table", "vehicle"]
    rocks = [name for name, spec in world.objects.items() if spec.cls == "rock"]
    assert rocks == ["Rock #12", "Rock #3", "Rock #7"]
    assert len({world.objects[r].size for r in rocks}) == 3
    assert world.objects["cup"].pose == "standing"
    assert world.objects["heavy block"].weight == 3.0
    graspable = [s for s in world.objects.values() if s.name != "heavy block"]
    assert all(spec.width < 0.07 for spec in graspable)
    rock = world.objects["Rock #12"]
    assert rock.location == (0.55, 0.12, 0.625 + 0.045 / 2)
    assert (rock.yaw, rock.surface, rock.weight) == (0.4, "rough", 0.25)
    cup = world.objects["cup"]
    assert cup.location[2] == pytest.approx(0.625 + 0.10 / 2)
    for name in ("shelf", "vehicle"):
        x, y, _ = world.surfaces[name].center
        assert (x * x + y * y) ** 0.5 <= 0.7
    assert world.surfaces["shelf"].top > world.surfaces["table"].top
    assert world.placement.objects == tuple(world.objects)
    assert world.placement.clearance == 0.04


def test_tiny_world():
    world = load_world(WORLDS / "one_rock.yaml")
    assert list(world.objects) == ["Rock #12"] and sorted(world.surfaces) == ["shelf", "table"]


def test_defaults_and_unknown_location():
    text = WORLD_EXAMPLE + (
        'objects: {"R": {class: rock, size: [0.06, 0.05, 0.04], on: table, at: unknown, '
        "true_at: [0.5, 0.1]}}\n"
    )
    spec = parse_world(parse_yaml(text, "w.yaml")).objects["R"]
    assert spec.location is None
    assert spec.true_location == (0.5, 0.1, 0.645)
    assert (spec.yaw, spec.pose, spec.balance, spec.surface) == (0.0, "lying", "even", "smooth")
    assert (spec.pliable, spec.breakable, spec.elastic, spec.color) == (
        "hard",
        False,
        "plastic",
        None,
    )


BAD = {
    "unknown top key": (
        WORLD_EXAMPLE + "objets: {}\n",
        "w.yaml:5:1: error: unknown key 'objets' in the world file (did you mean 'objects'?)",
    ),
    "unknown object key": (
        one_object("size: [0.06, 0.05, 0.04], on: table, at: [0.5, 0.0], wieght: 1"),
        "w.yaml:5:83: error: unknown key 'wieght' in object 'R' (did you mean 'weight'?)",
    ),
    "unknown surface": (
        one_object("size: [0.06, 0.05, 0.04], on: tabel, at: [0.5, 0.0]"),
        "w.yaml:5:60: error: unknown surface 'tabel' for object 'R' (did you mean 'table'?)",
    ),
    "negative size": (
        one_object("size: [0.06, -0.05, 0.04], on: table, at: [0.5, 0.0]"),
        "w.yaml:5:43: error: the size of object 'R' must be greater than 0, not -0.05",
    ),
    "sizes not decreasing": (
        one_object("size: [0.04, 0.05, 0.06], on: table, at: [0.5, 0.0]"),
        "w.yaml:5:36: error: the size of object 'R' must be in decreasing order "
        "(length >= width >= depth), not [0.04, 0.05, 0.06] (write [0.06, 0.05, 0.04])",
    ),
    "off its surface": (
        one_object("size: [0.06, 0.05, 0.04], on: table, at: [0.99, 0.0]"),
        "w.yaml:5:71: error: object 'R' is not on the top of 'table': its box reaches beyond "
        "[0.0, -0.8]-[1.0, 0.8] (move it inside the top area, or turn it (yaw))",
    ),
    "two objects overlap": (
        WORLD_EXAMPLE
        + f"objects:\n  A: {ROCK}\n"
        + "  B: {class: rock, size: [0.06, 0.05, 0.04], on: table, at: [0.52, 0.01]}\n",
        "w.yaml:7:61: error: object 'B' overlaps object 'A' (at line 6) "
        "(move one of them: their boxes share space)",
    ),
    "bad pose": (
        one_object("size: [0.06, 0.05, 0.04], on: table, at: [0.5, 0.0], pose: lieing"),
        "w.yaml:5:89: error: the pose of object 'R' cannot be 'lieing' (did you mean 'lying'?)",
    ),
    "text for a number": (
        one_object("size: [0.06, 0.05, 0.04], on: table, at: [0.5, 0.0], weight: heavy"),
        "w.yaml:5:91: error: the weight of object 'R' must be a number, not the text 'heavy'",
    ),
    "quoted number": (
        one_object('size: [0.06, 0.05, 0.04], on: table, at: [0.5, "0.0"]'),
        "w.yaml:5:77: error: the position (at) of object 'R' must be a number, not the text "
        "'0.0' (drop the quotes: write 0.0)",
    ),
    "short position": (
        one_object("size: [0.06, 0.05, 0.04], on: table, at: [0.5]"),
        "w.yaml:5:71: error: the position (at) of object 'R' must be a list of 2 numbers "
        "[x, y], not a list of 1",
    ),
    "unknown without true_at": (
        one_object("size: [0.06, 0.05, 0.04], on: table, at: unknown"),
        "w.yaml:5:71: error: object 'R' is at 'unknown' and needs 'true_at: [x, y]' "
        "(the simulation still has to put it somewhere)",
    ),
    "outside the workspace": (
        one_object("size: [0.06, 0.05, 0.04], on: table, at: [0.5, -0.7]").replace(
            "min: [-0.2, -0.8, 0.605]", "min: [-0.2, -0.5, 0.605]"
        ),
        "w.yaml:5:71: error: object 'R' is not inside the workspace "
        "[-0.2, -0.5, 0.605]-[1.0, 0.8, 1.4] (move it, or make the workspace larger)",
    ),
    "workspace max below min": (
        WORLD_EXAMPLE.replace("max: [1.0, 0.8, 1.4]", "max: [1.0, -0.9, 1.4]") + "objects: {}\n",
        "w.yaml:3:44: error: the workspace's max y (-0.9) must be greater than its min y (-0.8)",
    ),
    "unknown surface kind": (
        WORLD_EXAMPLE.replace("kind: table", "kind: tabel") + "objects: {}\n",
        "w.yaml:4:26: error: the kind of surface 'table' cannot be 'tabel' (did you mean 'table'?)",
    ),
    "object named like a surface": (
        WORLD_EXAMPLE + f'objects: {{"table": {ROCK}}}\n',
        "w.yaml:5:11: error: object 'table' has the name of a surface (rename one of them)",
    ),
    "placement of an unknown object": (
        WORLD_EXAMPLE
        + f'objects: {{"Rock": {ROCK}}}\n'
        + "placement: {on: table, region: {min: [0.3, -0.2], max: [0.6, 0.2]}, "
        + 'objects: ["Rokc"]}\n',
        "w.yaml:6:79: error: unknown object 'Rokc' in the placement (did you mean 'Rock'?)",
    ),
    "placement region off the surface": (
        WORLD_EXAMPLE
        + f'objects: {{"R": {ROCK}}}\n'
        + "placement: {on: table, region: {min: [0.3, -0.2], max: [1.6, 0.2]}}\n",
        "w.yaml:6:32: error: the placement region [0.3, -0.2]-[1.6, 0.2] is not on the top of "
        "'table' ([0.0, -0.8]-[1.0, 0.8])",
    ),
    "no objects": (WORLD_EXAMPLE, "w.yaml:1:1: error: the world file needs a 'objects' key"),
}


@pytest.mark.parametrize("case", list(BAD))
def test_mistakes_are_located(case):
    text, message = BAD[case]
    with pytest.raises(PomdpcError) as caught:
        parse_world(parse_yaml(text, "w.yaml"))
    assert str(caught.value) == message


def test_missing_file_is_located(tmp_path):
    with pytest.raises(PomdpcError, match="no such file"):
        load_world(tmp_path / "nope.yaml")
