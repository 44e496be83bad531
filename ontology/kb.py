"""The knowledge base: block classes and instances, with inheritance and parameter override.

Resolution rules (documented in docs/ontology.md and tested):

- A **class** inherits the parameter declarations and the op templates of its ancestors
  (root first); a subclass may re-declare a parameter to change its default or its doc.
- An **instance** belongs to one class and may ``inherit`` from a parent instance of the same
  class or of an ancestor class. Its parameter value is looked up along the instance chain
  (itself, its parent instance, the parent's parent, ...): the first instance that sets it
  wins, so an instance *overrides* single parameters and inherits the rest. When no instance
  sets it, the most specific class default applies; when there is none, the parameter is
  missing (an error as soon as a rule needs it).
- Every resolved value remembers who supplied it: an instance name, or ``class Name`` for a
  default. The upper tier copies this into ``Op.origin``.

Examples
--------
>>> from ontology.source import parse_classes, parse_instances
>>> classes = parse_classes('''
... Interaction: {parameters: {cost: {type: number, default: 1}}}
... Introduction: {parent: Interaction, parameters: {p: {type: probability}}}
... ''')
>>> instances = parse_instances('''
... Introduction0: {class: Introduction, parameters: {p: 0.8}}
... Introduction1: {inherits: Introduction0, parameters: {cost: 2}}
... ''')
>>> kb = KnowledgeBase(classes, instances)
>>> r = kb.resolve("Introduction1")
>>> r.value("p"), r.supplier("p"), r.value("cost"), r.supplier("cost")
(0.8, 'Introduction0', 2.0, 'Introduction1')
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

from compiler.errors import OntologyError, did_you_mean
from ontology.source import ClassSpec, InstanceSpec, ParameterSpec, check_value, unique_names


@dataclass(frozen=True)
class ResolvedParameter:
    """One parameter value of an instance and where it came from.

    Parameters
    ----------
    value : object
        The value (``float`` for numbers).
    supplier : str
        The instance that set it, or ``"class NAME"`` for a class default.
    overrides : tuple of str
        Ancestor instances that also set it and were overridden (nearest first).
    """

    value: Any
    supplier: str
    overrides: tuple[str, ...] = ()

    def to_json(self) -> dict[str, Any]:
        """JSON-ready form used in ``Op.origin``."""
        return {"value": self.value, "from": self.supplier, "overrides": list(self.overrides)}


@dataclass(frozen=True)
class ResolvedInstance:
    """An instance with every declared parameter resolved along its inheritance chain."""

    name: str
    cls: str
    classes: tuple[str, ...]
    chain: tuple[str, ...]
    parameters: Mapping[str, ResolvedParameter]
    missing: tuple[str, ...]
    source: str = ""

    def value(self, name: str) -> Any:
        """The value of parameter ``name`` (KeyError if missing or undeclared)."""
        return self.parameters[name].value

    def supplier(self, name: str) -> str:
        """Who supplied parameter ``name``."""
        return self.parameters[name].supplier

    def is_a(self, cls: str) -> bool:
        """True if the instance's class is ``cls`` or a subclass of it."""
        return cls in self.classes


class KnowledgeBase:
    """Block classes and instances, checked and resolvable.

    Parameters
    ----------
    classes : iterable of ClassSpec
    instances : iterable of InstanceSpec

    Raises
    ------
    OntologyError
        On an unknown parent class or instance, an inheritance cycle, an undeclared parameter
        or a value of the wrong type, each located in the source file with a hint.
    """

    def __init__(self, classes: Iterable[ClassSpec], instances: Iterable[InstanceSpec]):
        self._class_list = list(classes)
        self._instance_list = list(instances)
        unique_names(self._class_list, "class")
        unique_names(self._instance_list, "instance")
        self.classes: dict[str, ClassSpec] = {c.name: c for c in self._class_list}
        self.instances: dict[str, InstanceSpec] = {i.name: i for i in self._instance_list}
        self._chains: dict[str, tuple[str, ...]] = {}
        for cls in self._class_list:
            self._chains[cls.name] = self._class_chain(cls)
        self._instance_class: dict[str, str] = {}
        for inst in self._instance_list:
            self._instance_class[inst.name] = self._class_of(inst)
        for inst in self._instance_list:
            self._check_parameters(inst)

    # -- construction checks ----------------------------------------------------------
    def _class_chain(self, cls: ClassSpec) -> tuple[str, ...]:
        """Names from ``cls`` up to its root, checking parents exist and never loop."""
        chain = [cls.name]
        current = cls
        while current.parent is not None:
            if current.parent not in self.classes:
                raise OntologyError(
                    f"class '{current.name}' names an unknown parent class '{current.parent}'",
                    current.location,
                    did_you_mean(current.parent, self.classes),
                )
            if current.parent in chain:
                cycle = " -> ".join([*chain, current.parent])
                raise OntologyError(f"class inheritance cycle: {cycle}", cls.location)
            chain.append(current.parent)
            current = self.classes[current.parent]
        return tuple(chain)

    def instance_chain(self, name: str) -> tuple[str, ...]:
        """Instance names from ``name`` up its ``inherits`` links (nearest first)."""
        chain = [name]
        current = self.instances[name]
        while current.inherits is not None:
            if current.inherits not in self.instances:
                raise OntologyError(
                    f"instance '{current.name}' inherits from unknown instance "
                    f"'{current.inherits}'",
                    current.location,
                    did_you_mean(current.inherits, self.instances),
                )
            if current.inherits in chain:
                cycle = " -> ".join([*chain, current.inherits])
                raise OntologyError(
                    f"instance inheritance cycle: {cycle}",
                    self.instances[name].location,
                    "an instance may not (indirectly) inherit from itself",
                )
            chain.append(current.inherits)
            current = self.instances[current.inherits]
        return tuple(chain)

    def _class_of(self, inst: InstanceSpec) -> str:
        chain = self.instance_chain(inst.name)
        declared = [self.instances[n].cls for n in chain if self.instances[n].cls is not None]
        cls = declared[0]  # every chain ends in an instance with a class (checked on parse)
        if cls not in self.classes:
            raise OntologyError(
                f"instance '{inst.name}' is of unknown class '{cls}'",
                inst.location,
                did_you_mean(cls, self.classes),
            )
        for ancestor in chain[1:]:
            parent_cls = self.instances[ancestor].cls
            if parent_cls is not None and parent_cls not in self._chains[cls]:
                raise OntologyError(
                    f"instance '{inst.name}' of class '{cls}' cannot inherit from "
                    f"'{ancestor}' of class '{parent_cls}'",
                    inst.location,
                    f"a parent instance must be of class '{cls}' or one of its ancestors "
                    f"({', '.join(self._chains[cls][1:]) or 'none'})",
                )
        return cls

    def _check_parameters(self, inst: InstanceSpec) -> None:
        declared = self.parameter_specs(self._instance_class[inst.name])
        for key, value in inst.parameters.items():
            location = inst.parameter_locations.get(key, inst.location)
            if key not in declared:
                raise OntologyError(
                    f"class '{self._instance_class[inst.name]}' has no parameter '{key}' "
                    f"(instance '{inst.name}')",
                    location,
                    did_you_mean(key, declared),
                )
            check_value(declared[key].type, value, key, inst.value_locations.get(key, location))

    # -- classes ----------------------------------------------------------------------
    def ancestors(self, cls: str) -> tuple[str, ...]:
        """``cls`` and its ancestor classes, most specific first."""
        return self._chains[cls]

    def subclasses(self, cls: str) -> list[str]:
        """Every class that is ``cls`` or below it, in file order."""
        return [c for c, chain in self._chains.items() if cls in chain]

    def parameter_specs(self, cls: str) -> dict[str, ParameterSpec]:
        """Declared parameters of ``cls`` including inherited ones (subclass wins)."""
        specs: dict[str, ParameterSpec] = {}
        for name in reversed(self._chains[cls]):
            for spec in self.classes[name].parameters:
                specs[spec.name] = spec
        return specs

    def parameter_declarer(self, cls: str, parameter: str) -> str:
        """The most specific class in ``cls``'s chain that declares ``parameter``."""
        for name in self._chains[cls]:
            if any(p.name == parameter for p in self.classes[name].parameters):
                return name
        raise KeyError(parameter)

    def op_templates(self, cls: str) -> list[tuple[str, Mapping[str, Any]]]:
        """``(declaring class, template)`` of ``cls`` and its ancestors, root first."""
        return [(name, op) for name in reversed(self._chains[cls]) for op in self.classes[name].ops]

    # -- instances --------------------------------------------------------------------
    def class_of(self, instance: str) -> str:
        """The class of ``instance``."""
        return self._instance_class[instance]

    def instances_of(self, cls: str) -> list[str]:
        """Instances whose class is ``cls`` or a subclass of it, in file order."""
        return [n for n, c in self._instance_class.items() if cls in self._chains[c]]

    def suggest_instance(self, name: str, cls: str | None = None) -> str:
        """A did-you-mean hint for an unknown instance (restricted to ``cls`` if given)."""
        pool = self.instances_of(cls) if cls else list(self.instances)
        hint = did_you_mean(name, pool)
        if cls and hint.startswith("expected"):
            return f"instances of '{cls}': " + hint.removeprefix("expected one of ")
        return hint

    def resolve(self, name: str) -> ResolvedInstance:
        """Resolve every declared parameter of instance ``name`` (see the module docstring).

        Parameters
        ----------
        name : str
            An instance name.

        Returns
        -------
        ResolvedInstance

        Examples
        --------
        >>> from ontology.source import parse_classes, parse_instances
        >>> kb = KnowledgeBase(parse_classes("A: {parameters: {x: {default: 1}}}"),
        ...                    parse_instances("a0: {class: A}"))
        >>> kb.resolve("a0").supplier("x")
        'class A'
        """
        if name not in self.instances:
            raise KeyError(name)
        cls = self._instance_class[name]
        chain = self.instance_chain(name)
        resolved: dict[str, ResolvedParameter] = {}
        missing = []
        for key, spec in self.parameter_specs(cls).items():
            setters = [n for n in chain if key in self.instances[n].parameters]
            if setters:
                value = check_value(
                    spec.type, self.instances[setters[0]].parameters[key], key, None
                )
                resolved[key] = ResolvedParameter(value, setters[0], tuple(setters[1:]))
            elif spec.default is not None:
                declarer = self.parameter_declarer(cls, key)
                resolved[key] = ResolvedParameter(spec.default, f"class {declarer}")
            else:
                missing.append(key)
        return ResolvedInstance(
            name=name,
            cls=cls,
            classes=self._chains[cls],
            chain=chain,
            parameters=resolved,
            missing=tuple(missing),
            source=self.instances[name].source,
        )

    def resolve_class_defaults(self, cls: str) -> ResolvedInstance:
        """The defaults of ``cls`` as a pseudo-instance (used for a ``"*"`` rule argument)."""
        resolved = {}
        missing = []
        for key, spec in self.parameter_specs(cls).items():
            if spec.default is None:
                missing.append(key)
            else:
                declarer = self.parameter_declarer(cls, key)
                resolved[key] = ResolvedParameter(spec.default, f"class {declarer}")
        return ResolvedInstance(
            f"*{cls}", cls, self._chains[cls], (), resolved, tuple(missing), "class defaults"
        )

    # -- derived knowledge bases ------------------------------------------------------
    def extended(self, instances: Sequence[InstanceSpec]) -> KnowledgeBase:
        """A new knowledge base with more instances (e.g. a scenario's own instances)."""
        return KnowledgeBase(self._class_list, [*self._instance_list, *instances])

    def with_parameter(self, instance: str, parameter: str, value: Any) -> KnowledgeBase:
        """A new knowledge base where ``instance`` sets ``parameter`` to ``value`` itself.

        Examples
        --------
        >>> from ontology.source import parse_classes, parse_instances
        >>> kb = KnowledgeBase(parse_classes("A: {parameters: {x: {default: 1}}}"),
        ...                    parse_instances("a0: {class: A}"))
        >>> kb.with_parameter("a0", "x", 5).resolve("a0").value("x")
        5.0
        """
        updated = [
            replace(i, parameters={**i.parameters, parameter: value}) if i.name == instance else i
            for i in self._instance_list
        ]
        if instance not in self.instances:
            raise KeyError(instance)
        return KnowledgeBase(self._class_list, updated)

    @property
    def class_list(self) -> list[ClassSpec]:
        """The classes in source order."""
        return list(self._class_list)

    @property
    def instance_list(self) -> list[InstanceSpec]:
        """The instances in source order."""
        return list(self._instance_list)
