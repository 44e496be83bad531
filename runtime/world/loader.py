"""Read a world file (``scenarios/worlds/*.yaml``) into a :class:`WorldDescription`.

The format is ``docs/world-format.md``. The file is read with :mod:`compiler.yaml_lines`, so
every mistake is a :class:`~compiler.errors.ScenarioError` (a ``PomdpcError``) at the
``FILE:LINE:COL`` of the value at fault, with a hint: unknown keys and names get the nearest
legal one, numbers follow the project's one rule (``YamlNode.as_number``), and the geometry is
checked: sizes positive and decreasing, every object on the top of its surface, inside the
workspace and clear of every other object and of the furniture.

Examples
--------
>>> from compiler.yaml_lines import parse_yaml
>>> text = (WORLD_EXAMPLE + 'objects: {"R": {class: rock, size: [0.05, 0.06, 0.04], '
...         'on: table, at: [0.5, 0.0]}}\\n')
>>> parse_world(parse_yaml(text, "w.yaml"))
Traceback (most recent call last):
...
compiler.errors.ScenarioError: w.yaml:5:36: error: the size of object 'R' must be in decreasing order (length >= width >= depth), not [0.05, 0.06, 0.04] (write [0.06, 0.05, 0.04])
"""  # noqa: E501

from __future__ import annotations

import os

from compiler.errors import ScenarioError, did_you_mean
from compiler.yaml_lines import YamlNode, load_yaml
from runtime.world.description import WorldDescription
from runtime.world.geometry import POSES, Vector, vertical_overlap
from runtime.world.specs import (
    BALANCES,
    ELASTICITIES,
    PLIABILITIES,
    SURFACE_KINDS,
    TEXTURES,
    ArmSpec,
    ObjectSpec,
    PlacementSpec,
    SurfaceSpec,
    WorkspaceSpec,
)

TOP_KEYS = ("world", "arm", "workspace", "surfaces", "objects", "placement")
ARM_KEYS = ("base", "reach", "shoulder", "lift_limit")
WORKSPACE_KEYS = ("min", "max", "cell")
SURFACE_KEYS = ("kind", "center", "size")
OBJECT_KEYS = (
    "class",
    "size",
    "on",
    "at",
    "true_at",
    "yaw",
    "pose",
    "weight",
    "balance",
    "surface",
    "pliable",
    "breakable",
    "elastic",
    "color",
)
PLACEMENT_KEYS = ("on", "region", "objects", "clearance")
REGION_KEYS = ("min", "max")
#: Default edge of a tessellation cube, metres.
DEFAULT_CELL = 0.02
#: Default gap kept between randomly placed boxes, metres.
DEFAULT_CLEARANCE = 0.02
#: Most cubes a workspace may be cut into (a 2 cm grid over 2 m x 2 m x 1 m is 500,000).
MAX_CELLS = 10_000_000
#: Subject names the world model keeps for itself.
RESERVED_NAMES = ("hand",)

#: A minimal head of a world file (arm, workspace, a table), for examples and tests.
WORLD_EXAMPLE = (
    "world: w\n"
    "arm: {base: [0, 0, 0.625], reach: 0.85}\n"
    "workspace: {min: [-0.2, -0.8, 0.605], max: [1.0, 0.8, 1.4], cell: 0.02}\n"
    "surfaces: {table: {kind: table, center: [0.5, 0, 0.3125], size: [1.0, 1.6, 0.625]}}\n"
)


def load_world(path: str | os.PathLike[str]) -> WorldDescription:
    """Read and check a world file.

    Parameters
    ----------
    path : path-like
        A world file (``scenarios/worlds/rocks.yaml``).

    Returns
    -------
    WorldDescription

    Raises
    ------
    ScenarioError
        With ``FILE:LINE:COL`` and a hint, for every mistake in the file.

    Examples
    --------
    >>> load_world("scenarios/worlds/one_rock.yaml").objects["Rock #12"].on
    'table'
    """
    return parse_world(load_yaml(path), os.fspath(path))


def parse_world(root: YamlNode, path: str = "") -> WorldDescription:
    """Check a world document (see :func:`load_world`) and build its description.

    Parameters
    ----------
    root : YamlNode
        The document, from :func:`compiler.yaml_lines.parse_yaml` or ``load_yaml``.
    path : str
        Kept in the description.

    Returns
    -------
    WorldDescription

    Examples
    --------
    >>> from compiler.yaml_lines import parse_yaml
    >>> world = parse_world(parse_yaml(WORLD_EXAMPLE + "objects: {}\\n"))
    >>> world.workspace.shape, world.surfaces["table"].top
    ((60, 80, 40), 0.625)
    """
    root.check_keys(TOP_KEYS, "the world file", required=("world", "arm", "workspace"))
    name = root["world"].as_name("the world's name")
    arm = _arm(root["arm"])
    workspace = _workspace(root["workspace"])
    surfaces = _surfaces(_required(root, "surfaces", "the world file"), workspace)
    objects = _objects(_required(root, "objects", "the world file"), surfaces, workspace)
    placement = None
    if "placement" in root:
        placement = _placement(root["placement"], surfaces, objects)
    return WorldDescription(name, arm, workspace, surfaces, objects, placement, path)


def _required(node: YamlNode, key: str, what: str) -> YamlNode:
    if key not in node:
        raise node.error(f"{what} needs a '{key}' key")
    return node[key]


def _vector(node: YamlNode, size: int, what: str) -> tuple[float, ...]:
    """A list of ``size`` numbers, each checked at its own token."""
    form = "[x, y, z]" if size == 3 else "[x, y]"
    if not node.is_sequence or len(node.value) != size:
        raise node.error(f"{what} must be a list of {size} numbers {form}, not {_shown(node)}")
    return tuple(item.as_number(what) for item in node.items())


def _shown(node: YamlNode) -> str:
    if node.is_sequence:
        return f"a list of {len(node.value)}"
    return node.describe()


def _choice(node: YamlNode, choices: tuple[str, ...], what: str) -> str:
    value = node.as_name(what)
    if value not in choices:
        raise node.error(f"{what} cannot be '{value}'", did_you_mean(value, choices))
    return value


def _arm(node: YamlNode) -> ArmSpec:
    node.check_keys(ARM_KEYS, "arm", required=("base", "reach"))
    base = _vector(node["base"], 3, "the arm's base")
    reach = node["reach"].as_number("the arm's reach", positive=True)
    shoulder = _vector(node["shoulder"], 3, "the arm's shoulder") if "shoulder" in node else base
    lift_limit = (
        node["lift_limit"].as_number("the arm's lift limit", positive=True)
        if "lift_limit" in node
        else ArmSpec.lift_limit
    )
    return ArmSpec(base, reach, shoulder, lift_limit)  # type: ignore[arg-type]


def _workspace(node: YamlNode) -> WorkspaceSpec:
    node.check_keys(WORKSPACE_KEYS, "workspace", required=("min", "max"))
    low = _vector(node["min"], 3, "the workspace's min")
    high = _vector(node["max"], 3, "the workspace's max")
    for axis, lo, hi in zip("xyz", low, high, strict=True):
        if hi <= lo:
            raise node["max"].error(
                f"the workspace's max {axis} ({hi:g}) must be greater than its min {axis} ({lo:g})"
            )
    cell = DEFAULT_CELL
    if "cell" in node:
        cell = node["cell"].as_number("the workspace's cell", positive=True)
    workspace = WorkspaceSpec(low, high, cell)  # type: ignore[arg-type]
    cells = workspace.shape[0] * workspace.shape[1] * workspace.shape[2]
    if cells > MAX_CELLS:
        raise (node["cell"] if "cell" in node else node).error(
            f"the workspace cut into cubes of {cell:g} m has {cells:,} cells, "
            f"more than {MAX_CELLS:,}",
            "use larger cubes or a smaller workspace",
        )
    return workspace


def _surfaces(node: YamlNode, workspace: WorkspaceSpec) -> dict[str, SurfaceSpec]:
    node.expect("mapping", "surfaces")
    surfaces: dict[str, SurfaceSpec] = {}
    for name, key_location, entry in node.entries():
        _check_name(name, key_location, "surface")
        what = f"surface '{name}'"
        entry.check_keys(SURFACE_KEYS, what, required=("kind", "center", "size"))
        kind = _choice(entry["kind"], SURFACE_KINDS, f"the kind of {what}")
        center = _vector(entry["center"], 3, f"the center of {what}")
        size = _vector(entry["size"], 3, f"the size of {what}")
        _positive_sizes(entry["size"], size, what)
        surface = SurfaceSpec(name, kind, center, size)  # type: ignore[arg-type]
        _surface_in_workspace(entry["center"], surface, workspace)
        for other in surfaces.values():
            if _boxes_meet(surface, other):
                raise entry["center"].error(
                    f"{what} overlaps surface '{other.name}'",
                    "furniture may touch but not pass through each other",
                )
        surfaces[name] = surface
    return surfaces


def _check_name(name: str, location: object, kind: str) -> None:
    if not name.strip():
        raise ScenarioError(f"a {kind} needs a name", location)  # type: ignore[arg-type]
    if name in RESERVED_NAMES:
        raise ScenarioError(
            f"'{name}' is kept for the world model's own facts; a {kind} cannot be named so",
            location,  # type: ignore[arg-type]
            "choose another name",
        )


def _positive_sizes(node: YamlNode, size: tuple[float, ...], what: str) -> None:
    for item, value in zip(node.items(), size, strict=True):
        if value <= 0:
            raise item.error(f"the size of {what} must be greater than 0, not {item.text}")


def _surface_in_workspace(node: YamlNode, surface: SurfaceSpec, workspace: WorkspaceSpec) -> None:
    low, high = surface.top_low, surface.top_high
    meets_xy = all(
        lo < w_hi and hi > w_lo
        for lo, hi, w_lo, w_hi in zip(low, high, workspace.low[:2], workspace.high[:2], strict=True)
    )
    if not meets_xy or not workspace.low[2] <= surface.top <= workspace.high[2]:
        raise node.error(
            f"the top of surface '{surface.name}' (z = {surface.top:g}) lies outside the "
            f"workspace {list(workspace.low)}-{list(workspace.high)}",
            "objects stand on a surface's top, so it must be inside the tessellated space",
        )


def _boxes_meet(a: SurfaceSpec, b: SurfaceSpec) -> bool:
    return a.footprint().overlaps(b.footprint()) and vertical_overlap(
        (a.bottom, a.top), (b.bottom, b.top)
    )


def _objects(
    node: YamlNode, surfaces: dict[str, SurfaceSpec], workspace: WorkspaceSpec
) -> dict[str, ObjectSpec]:
    node.expect("mapping", "objects")
    objects: dict[str, ObjectSpec] = {}
    places: dict[str, YamlNode] = {}
    for name, key_location, entry in node.entries():
        _check_name(name, key_location, "object")
        if name in surfaces:
            raise ScenarioError(
                f"object '{name}' has the name of a surface", key_location, "rename one of them"
            )
        spec, place = _object(name, entry, surfaces)
        _object_fits(spec, place, surfaces[spec.on], workspace)
        for other in objects.values():
            if _objects_meet(spec, other):
                raise place.error(
                    f"object '{name}' overlaps object '{other.name}' "
                    f"(at line {places[other.name].location.line})",
                    "move one of them: their boxes share space",
                )
        objects[name] = spec
        places[name] = place
    return objects


def _object(
    name: str, entry: YamlNode, surfaces: dict[str, SurfaceSpec]
) -> tuple[ObjectSpec, YamlNode]:
    """The object's record and the node that places it (``at``, or ``true_at``)."""
    what = f"object '{name}'"
    entry.check_keys(OBJECT_KEYS, what, required=("class", "size", "on", "at"))
    cls = entry["class"].as_name(f"the class of {what}")
    size = _vector(entry["size"], 3, f"the size of {what}")
    _positive_sizes(entry["size"], size, what)
    if list(size) != sorted(size, reverse=True):
        shown = ", ".join(f"{v:g}" for v in size)
        fixed = ", ".join(f"{v:g}" for v in sorted(size, reverse=True))
        raise entry["size"].error(
            f"the size of {what} must be in decreasing order (length >= width >= depth), "
            f"not [{shown}]",
            f"write [{fixed}]",
        )
    on = entry["on"].as_name(f"the surface {what} is on")
    if on not in surfaces:
        raise entry["on"].error(f"unknown surface '{on}' for {what}", did_you_mean(on, surfaces))
    pose = _choice(entry["pose"], POSES, f"the pose of {what}") if "pose" in entry else "lying"
    yaw = entry["yaw"].as_number(f"the yaw of {what}") if "yaw" in entry else 0.0
    height = size[0] if pose == "standing" else size[2]
    z = surfaces[on].top + height / 2
    at = entry["at"]
    place = at
    if at.is_scalar and at.text == "unknown":
        location = None
        true_node = entry.get("true_at")
        if true_node is None:
            raise at.error(
                f"{what} is at 'unknown' and needs 'true_at: [x, y]'",
                "the simulation still has to put it somewhere",
            )
        place = true_node
        true_location: Vector | None = (
            *_vector(true_node, 2, f"the true position (true_at) of {what}"),
            z,
        )
    else:
        if "true_at" in entry:
            raise entry["true_at"].error(
                f"true_at of {what} is only for 'at: unknown'", "remove it, or write at: unknown"
            )
        if not at.is_sequence:
            raise at.error(
                f"the position (at) of {what} must be [x, y] or unknown, not {at.describe()}"
            )
        location = (*_vector(at, 2, f"the position (at) of {what}"), z)
        true_location = location
    weight = 0.1
    if "weight" in entry:
        weight = entry["weight"].as_number(f"the weight of {what}", positive=True)
    spec = ObjectSpec(
        name=name,
        cls=cls,
        size=size,  # type: ignore[arg-type]
        on=on,
        location=location,  # type: ignore[arg-type]
        yaw=yaw,
        pose=pose,
        weight=weight,
        balance=_feature(entry, "balance", BALANCES, what, "even"),
        surface=_feature(entry, "surface", TEXTURES, what, "smooth"),
        pliable=_feature(entry, "pliable", PLIABILITIES, what, "hard"),
        breakable=entry["breakable"].as_bool(f"breakable of {what}")
        if "breakable" in entry
        else False,
        elastic=_feature(entry, "elastic", ELASTICITIES, what, "plastic"),
        color=entry["color"].as_name(f"the color of {what}") if "color" in entry else None,
        true_location=true_location,  # type: ignore[arg-type]
    )
    return spec, place


def _feature(entry: YamlNode, key: str, choices: tuple[str, ...], what: str, default: str) -> str:
    if key not in entry:
        return default
    return _choice(entry[key], choices, f"the {key} of {what}")


def _object_fits(
    spec: ObjectSpec, place: YamlNode, surface: SurfaceSpec, workspace: WorkspaceSpec
) -> None:
    box = spec.footprint()
    if not box.inside(surface.top_low, surface.top_high):
        raise place.error(
            f"object '{spec.name}' is not on the top of '{surface.name}': its box reaches "
            f"beyond {list(surface.top_low)}-{list(surface.top_high)}",
            "move it inside the top area, or turn it (yaw)",
        )
    hx, hy = box.half_extent()
    x, y, z = spec.true_location  # type: ignore[misc]
    half = spec.height / 2
    corners = ((x - hx, y - hy, z - half), (x + hx, y + hy, z + half))
    if not all(workspace.contains(c) for c in corners):
        raise place.error(
            f"object '{spec.name}' is not inside the workspace "
            f"{list(workspace.low)}-{list(workspace.high)}",
            "move it, or make the workspace larger",
        )


def _objects_meet(a: ObjectSpec, b: ObjectSpec) -> bool:
    za, zb = a.true_location[2], b.true_location[2]  # type: ignore[index]
    low_a, low_b = za - a.height / 2, zb - b.height / 2
    if not vertical_overlap((low_a, low_a + a.height), (low_b, low_b + b.height)):
        return False
    return a.footprint().overlaps(b.footprint())


def _placement(
    node: YamlNode, surfaces: dict[str, SurfaceSpec], objects: dict[str, ObjectSpec]
) -> PlacementSpec:
    node.check_keys(PLACEMENT_KEYS, "placement", required=("on", "region"))
    on = node["on"].as_name("the placement's surface")
    if on not in surfaces:
        raise node["on"].error(
            f"unknown surface '{on}' for the placement", did_you_mean(on, surfaces)
        )
    surface = surfaces[on]
    region = node["region"].check_keys(REGION_KEYS, "the placement's region", REGION_KEYS)
    low = _vector(region["min"], 2, "the region's min")
    high = _vector(region["max"], 2, "the region's max")
    for axis, lo, hi in zip("xy", low, high, strict=True):
        if hi <= lo:
            raise region["max"].error(
                f"the region's max {axis} ({hi:g}) must be greater than its min {axis} ({lo:g})"
            )
    top_low, top_high = surface.top_low, surface.top_high
    if not all(
        t_lo <= lo and hi <= t_hi
        for lo, hi, t_lo, t_hi in zip(low, high, top_low, top_high, strict=True)
    ):
        raise node["region"].error(
            f"the placement region {list(low)}-{list(high)} is not on the top of '{on}' "
            f"({list(top_low)}-{list(top_high)})"
        )
    names = _placed_names(node.get("objects"), on, objects)
    clearance = DEFAULT_CLEARANCE
    if "clearance" in node:
        clearance = node["clearance"].as_number("the placement's clearance", 0.0)
    return PlacementSpec(on, low, high, names, clearance)  # type: ignore[arg-type]


def _placed_names(
    node: YamlNode | None, on: str, objects: dict[str, ObjectSpec]
) -> tuple[str, ...]:
    if node is None or (node.is_scalar and node.text == "all"):
        return tuple(name for name, spec in objects.items() if spec.on == on)
    if not node.is_sequence:
        raise node.error(
            f"the placement's objects must be 'all' or a list of names, not {node.describe()}"
        )
    names: list[str] = []
    for item in node.items():
        name = item.as_name("a placed object")
        if name not in objects:
            raise item.error(
                f"unknown object '{name}' in the placement", did_you_mean(name, objects)
            )
        if objects[name].on != on:
            raise item.error(
                f"object '{name}' is on '{objects[name].on}', not on the placement's '{on}'",
                "a placement moves objects around on one surface",
            )
        if name in names:
            raise item.error(f"object '{name}' is listed twice in the placement")
        names.append(name)
    return tuple(names)
