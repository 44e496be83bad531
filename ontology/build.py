"""Generate ``ontology/pomdpc.owl`` from its YAML source; ``--check`` verifies it is in sync.

Run ``python -m ontology.build`` after editing ``ontology/classes.yaml`` or
``building_blocks/*.yaml``; commit both the source and the regenerated ``.owl`` file.
``python -m ontology.build --check`` exits 1 (naming the first difference) when the committed
OWL file says something else than the source; the test suite runs the same check.

Examples
--------
>>> differences(load_source(), load_knowledge_base())
[]
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from ontology import OWL_FILE, load_knowledge_base, load_source
from ontology.kb import KnowledgeBase
from ontology.owl import write_owl


def describe(kb: KnowledgeBase) -> dict[str, object]:
    """A comparable summary: classes with their declarations and rules, resolved instances."""
    classes = {
        c.name: (c.parent, c.comment, tuple(p.to_json().items() for p in c.parameters), c.ops)
        for c in kb.class_list
    }
    instances = {}
    for inst in kb.instance_list:
        resolved = kb.resolve(inst.name)
        own = {k: resolved.parameters[k].value for k in inst.parameters}
        instances[inst.name] = (kb.class_of(inst.name), inst.inherits, own, inst.source)
    return {"classes": classes, "instances": instances}


def differences(expected: KnowledgeBase, actual: KnowledgeBase) -> list[str]:
    """Human-readable differences between two knowledge bases (empty when equal)."""
    out = []
    left, right = describe(expected), describe(actual)
    for section in ("classes", "instances"):
        mine, theirs = left[section], right[section]
        assert isinstance(mine, dict) and isinstance(theirs, dict)
        for name in sorted(set(mine) | set(theirs)):
            if name not in theirs:
                out.append(
                    f"{section[:-2] if section == 'classes' else 'instance'} '{name}' "
                    "is missing from the OWL file"
                )
            elif name not in mine:
                out.append(f"'{name}' is in the OWL file but not in the source")
            elif mine[name] != theirs[name]:
                out.append(f"'{name}' differs: source {mine[name]!r} vs OWL {theirs[name]!r}")
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """Write (or with ``--check`` verify) the OWL file; return the exit code."""
    parser = argparse.ArgumentParser(prog="python -m ontology.build", description=__doc__)
    parser.add_argument("--check", action="store_true", help="only verify the committed file")
    parser.add_argument("-o", "--output", default=str(OWL_FILE), help="where to write")
    args = parser.parse_args(argv)
    source = load_source()
    if args.check:
        found = differences(source, load_knowledge_base(args.output))
        for line in found:
            print(f"{args.output}: out of date: {line}", file=sys.stderr)
        if found:
            print("run: python -m ontology.build", file=sys.stderr)
        return 1 if found else 0
    write_owl(source, args.output)
    print(f"wrote {args.output}: {len(source.classes)} classes, {len(source.instances)} instances")
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
