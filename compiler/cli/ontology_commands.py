"""``pomdpc ontology``: print the knowledge base of building blocks.

- ``pomdpc ontology list [CLASS]``: the class tree (below CLASS) with the instances of each
  class;
- ``pomdpc ontology show INSTANCE``: an instance's class chain, parent instances, and every
  parameter with its value and where it comes from (the instance itself, an ancestor it
  inherits from, or a class default), marking overrides;
- ``pomdpc ontology build [--check]``: regenerate (or verify) ``ontology/pomdpc.owl`` from its
  YAML source.

``--owl FILE`` reads another ontology file; ``--json`` prints one JSON object.

Examples
--------
>>> from compiler.cli import main
>>> main(["ontology", "show", "Cup0"])
Cup0 (class Cup < Item)
  numbers: assumption: 95% of grasps succeed (the sequencer retries internally)
  storedAt = "Kitchen"   [Cup0, own]
  graspProbability = 0.95   [Cup0, own]
0
"""

from __future__ import annotations

import argparse
import json
from typing import TYPE_CHECKING, Any

from compiler.cli import outputs
from compiler.errors import Location, OntologyError, did_you_mean

if TYPE_CHECKING:
    from ontology.kb import KnowledgeBase


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``pomdpc ontology ...`` to the CLI."""
    parser = subparsers.add_parser(
        "ontology",
        help="print the knowledge base (classes, instances, parameters)",
        description=__doc__.split("Examples")[0],
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    commands = parser.add_subparsers(dest="ontology_command", metavar="SUBCOMMAND")
    commands.required = True

    listing = commands.add_parser("list", help="the class tree with the instances of each class")
    listing.add_argument("cls", nargs="?", metavar="CLASS", help="only this class and below")
    _common(listing)
    listing.set_defaults(handler=run_list)

    show = commands.add_parser("show", help="an instance's parameters and where each comes from")
    show.add_argument("instance", metavar="INSTANCE")
    _common(show)
    show.set_defaults(handler=run_show)

    build = commands.add_parser("build", help="regenerate ontology/pomdpc.owl from its source")
    build.add_argument("--check", action="store_true", help="only verify the committed file")
    build.set_defaults(handler=run_build)


def _common(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--owl", metavar="FILE", help="ontology file (default: the project's)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def _kb(args: argparse.Namespace) -> KnowledgeBase:
    # owlready2 comes with the ontology: only the ontology commands may pay for it
    from ontology import load_knowledge_base

    return load_knowledge_base(args.owl)


def _where(args: argparse.Namespace) -> Location:
    from ontology import OWL_FILE

    return Location(args.owl or str(OWL_FILE))


def run_list(args: argparse.Namespace) -> int:
    """Print the class tree (from ``args.cls`` down) with each class's own instances."""
    kb = _kb(args)
    roots = [c.name for c in kb.class_list if c.parent is None]
    if args.cls is not None:
        if args.cls not in kb.classes:
            raise OntologyError(
                f"unknown class '{args.cls}'", _where(args), did_you_mean(args.cls, kb.classes)
            )
        roots = [args.cls]
    children: dict[str, list[str]] = {}
    for cls in kb.class_list:
        if cls.parent is not None:
            children.setdefault(cls.parent, []).append(cls.name)
    own: dict[str, list[str]] = {}
    for name in kb.instances:
        own.setdefault(kb.class_of(name), []).append(name)
    if args.json:
        tree = [_tree_json(kb, root, children, own) for root in roots]
        print(json.dumps({"classes": tree}, indent=2))
        return 0
    for root in roots:
        for depth, name in _walk(root, children):
            instances = own.get(name, [])
            suffix = f": {', '.join(instances)}" if instances else ""
            print(f"{'  ' * depth}{name}{suffix}")
    return 0


def _walk(root: str, children: dict[str, list[str]], depth: int = 0) -> list[tuple[int, str]]:
    out = [(depth, root)]
    for child in children.get(root, []):
        out.extend(_walk(child, children, depth + 1))
    return out


def _tree_json(
    kb: KnowledgeBase, name: str, children: dict[str, list[str]], own: dict[str, list[str]]
) -> dict[str, Any]:
    return {
        "class": name,
        "comment": kb.classes[name].comment,
        "parameters": sorted(p.name for p in kb.classes[name].parameters),
        "instances": own.get(name, []),
        "subclasses": [_tree_json(kb, c, children, own) for c in children.get(name, [])],
    }


def run_show(args: argparse.Namespace) -> int:
    """Print one instance with every parameter, its value and its supplier."""
    kb = _kb(args)
    if args.instance not in kb.instances:
        raise OntologyError(
            f"unknown instance '{args.instance}'",
            _where(args),
            kb.suggest_instance(args.instance),
        )
    resolved = kb.resolve(args.instance)
    spec = kb.instances[args.instance]
    declared = kb.parameter_specs(resolved.cls)
    if args.json:
        print(
            json.dumps(
                {
                    "instance": resolved.name,
                    "class": resolved.cls,
                    "classes": list(resolved.classes),
                    "inherits": list(resolved.chain[1:]),
                    "source": spec.source,
                    "comment": spec.comment,
                    "parameters": {k: v.to_json() for k, v in resolved.parameters.items()},
                    "missing": list(resolved.missing),
                },
                indent=2,
            )
        )
        return 0
    print(f"{resolved.name} (class {' < '.join(resolved.classes)})")
    if len(resolved.chain) > 1:
        print(f"  inherits from: {' -> '.join(resolved.chain[1:])}")
    if spec.comment:
        print(f"  {spec.comment}")
    if spec.source:
        print(f"  numbers: {spec.source}")
    for name, parameter in resolved.parameters.items():
        origin = parameter.supplier
        if parameter.overrides:
            origin += f", overrides {', '.join(parameter.overrides)}"
        elif origin == resolved.name:
            origin += ", own"
        value = (
            json.dumps(parameter.value)
            if not isinstance(parameter.value, float)
            else (f"{parameter.value:g}")
        )
        print(f"  {name} = {value}   [{origin}]")
    for name in resolved.missing:
        print(f"  {name} = (not set: {declared[name].doc or 'required'})")
    return 0


def run_build(args: argparse.Namespace) -> int:
    """Regenerate or verify the OWL file (``python -m ontology.build``)."""
    from ontology import OWL_FILE
    from ontology.build import main as build_main

    if not args.check:
        outputs.check_output_file(OWL_FILE, "the ontology")
    return build_main(["--check"] if args.check else [])
