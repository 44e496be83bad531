"""Read POMDPX (APPL/SARSOP factored XML) into a :class:`~compiler.ir.model.Model`.

The states become a :class:`~compiler.ir.space.FactoredSpace` with one variable per
``<StateVar>`` in declaration order (last fastest, the order of SARSOP's policies), marked
``observed`` where ``fullyObs="true"``; the observations one variable per ``<ObsVar>``. The
joint ``T``, ``O`` and ``b0`` are the products of the ``<CondProb>`` factors, built non-zero
by non-zero (:func:`~compiler.formats.pomdpx.factors.expand`); the ``<Func>`` s add up into
``R(s, a)`` (a reward on next-state or observation variables is taken in expectation).

Everything wrong in a file raises :class:`~compiler.errors.ModelFileError` at the line of the
element concerned, a row not summing to 1 (beyond ``TOLERANCES.typed``, as for ``.pomdp``) at
the ``<ProbTable>`` that wrote it; what SARSOP only warns about (parent combinations with no
distribution, ``uniform`` outside the initial belief, discount 1) loads with a located
:class:`~compiler.errors.PomdpcWarning`.

Why this module is long: it is the one place that turns each POMDPX element into arrays and
says, located at that element, what is wrong with it; splitting the declarations from the
factors would only pass the reader's state between two modules.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from compiler.errors import Location, ModelFileError, PomdpcWarning, did_you_mean
from compiler.formats.cassandra.tables import coo_arrays, support_triples
from compiler.formats.pomdpx.factors import DASH, STAR, FactorTable, expand, missing_rows
from compiler.formats.pomdpx.xml_tree import Element
from compiler.ir.check import TOLERANCES, off_one
from compiler.ir.limits import LimitError, check_nonzeros, check_space_size, space_size

#: how NumValues names its values, by kind of variable (SARSOP's convention)
NUMBERED_PREFIX = {"state": "s", "obs": "o", "action": "a"}
#: what a space of each kind of variable counts, for the size limit's message
SPACE_KINDS = {"state": "state", "obs": "observation", "action": "action"}
SOURCE = "__source"  # digits slot holding the flat index an expansion started from


@dataclass
class VariableInfo:
    """One declared variable (a StateVar contributes a ``prev`` and a ``curr`` entry)."""

    name: str
    values: list[str]
    kind: str  # "prev", "curr", "obs", "action", "reward"
    state: int = -1  # position of its StateVar
    observed: bool = False

    def __post_init__(self) -> None:
        self.index = {value: k for k, value in enumerate(self.values)}

    @property
    def size(self) -> int:
        return len(self.values)


@dataclass
class Factor:
    """A parsed CondProb / Func: ``child`` given ``parents``."""

    child: str
    parents: list[str]
    table: FactorTable
    element: Element


class PomdpxReader:
    """Turn the element tree of one POMDPX file into model arrays.

    Parameters
    ----------
    root : Element
        The ``<pomdpx>`` element.
    path : str
        File name used in locations.
    """

    def __init__(self, root: Element, path: str):
        self.root = root
        self.path = path
        self.warnings: list[PomdpcWarning] = []
        self.variables: dict[str, VariableInfo] = {}
        self.state_vars: list[tuple[VariableInfo, VariableInfo]] = []
        self.obs_vars: list[VariableInfo] = []
        self.action: VariableInfo | None = None
        self.discount = 0.0

    # -- messages --------------------------------------------------------------------
    def error(self, message: str, element: Element, hint: str | None = None) -> ModelFileError:
        """A :class:`ModelFileError` at ``element``'s position."""
        return ModelFileError(message, Location(self.path, element.line, element.column), hint)

    def warn(self, message: str, element: Element, hint: str | None = None) -> None:
        """Record a located warning."""
        location = Location(self.path, element.line, element.column)
        self.warnings.append(PomdpcWarning(message, location, hint))

    def _required(self, element: Element, tag: str) -> Element:
        found = element.child(tag)
        if found is None:
            raise self.error(f"<{element.tag}> has no <{tag}>", element)
        return found

    # -- declarations ----------------------------------------------------------------
    def read_header(self) -> None:
        """Check the root, read ``<Discount>`` and ``<Variable>``."""
        if self.root.tag.lower() != "pomdpx":
            raise self.error(f"the root element is <{self.root.tag}>, not <pomdpx>", self.root)
        discount = self._required(self.root, "Discount")
        try:
            self.discount = float(discount.text)
        except ValueError:
            raise self.error(f"discount '{discount.text}' is not a number", discount) from None
        if not 0.0 <= self.discount <= 1.0:
            raise self.error(f"discount {discount.text} is outside [0, 1]", discount)
        if self.discount == 1.0:
            self.warn(
                "discount 1.0: SARSOP and the POMDPX schema need a discount below 1", discount
            )
        declarations = self._required(self.root, "Variable")
        for element in declarations.children:
            tag = element.tag.lower()
            if tag == "statevar":
                self._state_var(element)
            elif tag == "obsvar":
                self.obs_vars.append(self._declare(element, "vname", "obs", "obs"))
                self._check_size([o.size for o in self.obs_vars], "observation", element)
            elif tag == "actionvar":
                if self.action is not None:
                    raise self.error("more than one <ActionVar>", element, "SARSOP supports one")
                self.action = self._declare(element, "vname", "action", "action")
            elif tag == "rewardvar":
                self._declare(element, "vname", "reward", None)
            else:
                raise self.error(f"unknown declaration <{element.tag}> in <Variable>", element)
        if not self.state_vars:
            raise self.error("no <StateVar> is declared", declarations)
        if self.action is None:
            raise self.error("no <ActionVar> is declared", declarations)
        n_states = space_size(p.size for p, _ in self.state_vars)
        try:  # T holds at least one entry per state and action: refuse before any table
            check_nonzeros(
                n_states * self.action.size,
                f"{n_states:,} states x {self.action.size:,} actions: the transitions would store",
            )
        except LimitError as exc:
            raise exc.located(Location(self.path, declarations.line, declarations.column)) from None

    def _state_var(self, element: Element) -> None:
        position = len(self.state_vars)
        observed = element.attrib.get("fullyObs", "false").strip().lower()
        if observed not in ("true", "false", "1", "0"):
            raise self.error(f"fullyObs='{observed}' is not a boolean", element)
        prev = self._declare(element, "vnamePrev", "prev", "state", position)
        curr = self._declare(element, "vnameCurr", "curr", "state", position)
        prev.observed = curr.observed = observed in ("true", "1")
        curr.values, curr.index = prev.values, prev.index
        self.state_vars.append((prev, curr))
        self._check_size([p.size for p, _ in self.state_vars], "state", element)

    def _check_size(self, sizes: list[int], kind: str, element: Element) -> None:
        """Refuse, at the declaration that passes it, a space over ``max_states``."""
        try:
            check_space_size(space_size(sizes), len(sizes), kind)
        except LimitError as exc:
            raise exc.located(Location(self.path, element.line, element.column)) from None

    def _declare(
        self, element: Element, attribute: str, kind: str, values_of: str | None, state: int = -1
    ) -> VariableInfo:
        name = element.attrib.get(attribute)
        if not name:
            raise self.error(f"<{element.tag}> has no {attribute}=", element)
        if name in self.variables:
            raise self.error(f"variable '{name}' is declared twice", element)
        values = self._values(element, values_of) if values_of else ["value"]
        info = VariableInfo(name, values, kind, state)
        self.variables[name] = info
        return info

    def _values(self, element: Element, kind: str) -> list[str]:
        enum, count = element.child("ValueEnum"), element.child("NumValues")
        if enum is not None:
            values = enum.text.split()
            if not values:
                raise self.error("<ValueEnum> is empty", enum)
            if len(set(values)) != len(values):
                twice = next(v for v in values if values.count(v) > 1)
                raise self.error(f"value '{twice}' is listed twice", enum)
            return values
        if count is not None:
            if not count.text.isdigit() or int(count.text) < 1:
                raise self.error(
                    f"<NumValues> must be a positive integer, not '{count.text}'", count
                )
            self._check_size([int(count.text)], SPACE_KINDS[kind], count)  # before the names
            return [f"{NUMBERED_PREFIX[kind]}{k}" for k in range(int(count.text))]
        raise self.error(f"<{element.tag}> has neither <ValueEnum> nor <NumValues>", element)

    # -- factors ---------------------------------------------------------------------
    def factors(
        self, section: str, allowed_child: set[str], allowed_parents: set[str]
    ) -> list[Factor]:
        """Parse every CondProb (or Func) of the ``section`` element(s)."""
        tag = "Func" if section == "RewardFunction" else "CondProb"
        found = []
        for block in self.root.all(section):
            for element in block.all(tag):
                found.append(self._factor(element, section, allowed_child, allowed_parents))
        return found

    def _factor(
        self, element: Element, section: str, allowed_child: set[str], allowed_parents: set[str]
    ) -> Factor:
        var = self._required(element, "Var")
        names = var.text.split()
        if len(names) != 1:
            raise self.error(f"<Var> must name one variable, not {len(names)}", var)
        child = self._known(names[0], var, allowed_child, section)
        parent_element = self._required(element, "Parent")
        parents = parent_element.text.split()
        if parents == ["null"] or parents == ["NULL"]:
            parents = []
        for name in parents:
            self._known(name, parent_element, allowed_parents, section)
        is_func = section == "RewardFunction"
        sizes = [self.variables[p].size for p in parents] + [
            1 if is_func else self.variables[child].size
        ]
        table = FactorTable(sizes)
        parameter = self._required(element, "Parameter")
        kind = parameter.attrib.get("type", "TBL").strip().upper()
        if kind != "TBL":
            raise self.error(
                f"Parameter type '{kind}' is not supported", parameter, "use type='TBL'"
            )
        tokens_expected = parents if is_func else parents + [child]
        for number, entry in enumerate(parameter.all("Entry")):
            positions = self._instance(entry, tokens_expected)
            if is_func:  # a Func's table has one column, the value
                positions.append(0)
            values = self._table(entry, section, table, positions, is_func)
            if values is None:
                table.set_identity(positions, number)
            elif values.size == 1 and min(positions) >= 0:
                table.set_single(positions, float(values.flat[0]), number)
            else:
                table.set_block(positions, values, number)
        table.build()
        if not is_func:
            self._check_sums(table, element, child, parents)
        return Factor(child, parents, table, element)

    def _known(self, name: str, element: Element, allowed: set[str], section: str) -> str:
        if name in allowed:
            return name
        if name in self.variables:
            raise self.error(f"variable '{name}' cannot appear here in <{section}>", element)
        raise self.error(f"unknown variable '{name}'", element, did_you_mean(name, self.variables))

    def _instance(self, entry: Element, names: list[str]) -> list[int]:
        instance = self._required(entry, "Instance")
        tokens = instance.text.split()
        if len(tokens) != len(names):
            raise self.error(
                f"<Instance> has {len(tokens)} tokens, expected {len(names)} "
                f"({' '.join(names) or 'none'})",
                instance,
            )
        positions = []
        for token, name in zip(tokens, names, strict=True):
            variable = self.variables[name]
            index = variable.index.get(token)
            if index is not None:
                positions.append(index)
            elif token == "*":
                positions.append(STAR)
            elif token == "-":
                positions.append(DASH)
            elif token.isdigit() and int(token) < variable.size:
                positions.append(int(token))
            else:
                raise self.error(
                    f"unknown value '{token}' of variable '{name}'",
                    instance,
                    did_you_mean(token, variable.values),
                )
        return positions

    def _table(
        self, entry: Element, section: str, table: FactorTable, positions: list[int], is_func: bool
    ) -> np.ndarray | None:
        """The numbers of an Entry's table (``None`` for ``identity``)."""
        tag = "ValueTable" if is_func else "ProbTable"
        element = self._required(entry, tag)
        shape = table.dash_shape(positions)
        text = element.text
        keyword = text.lower()
        if keyword == "identity" and not is_func:
            if positions[-2:] != [DASH, DASH] or table.sizes[-1] != table.sizes[-2]:
                raise self.error(
                    "'identity' needs '- -' as the last two Instance tokens over variables of "
                    "equal size",
                    element,
                )
            return None
        if keyword == "uniform" and not is_func:
            if section != "InitialStateBelief":
                self.warn("SARSOP accepts 'uniform' only in <InitialStateBelief>", element)
            return np.full(shape, 1.0 / float(table.sizes[-1]))
        tokens = text.split()
        try:
            values = np.array(tokens, dtype=np.float64)
        except ValueError:
            bad = next(t for t in tokens if not _is_float(t))
            raise self.error(f"'{bad}' in <{tag}> is not a number", element) from None
        if not np.isfinite(values).all():
            raise self.error(f"<{tag}> holds a non-finite number", element)
        expected = int(np.prod(shape, dtype=np.int64))
        if values.size != expected:
            raise self.error(
                f"<{tag}> has {values.size} numbers, the Instance's '-' tokens need {expected}",
                element,
            )
        if not is_func and values.size and values.min() < 0:
            raise self.error(
                f"<{tag}> holds the negative probability {float(values.min()):.12g}", element
            )
        return values

    def _check_sums(
        self, table: FactorTable, element: Element, child: str, parents: list[str]
    ) -> None:
        """Refuse a row that is not a distribution, at the Entry that wrote it last.

        The tolerance is the checker's for typed-in files (:data:`TOLERANCES` ``.typed``, as
        for ``.pomdp``); an absent row (no Entry gives it) is SARSOP's "missing transitions",
        warned about when the joint model is built.
        """
        keys, sums = table.row_sums()
        bad = np.flatnonzero(off_one(sums, TOLERANCES.typed))
        if not bad.size:
            return
        key = int(keys[bad[0]])
        given = f" given {self._describe(parents, table.decode_row(key))}" if parents else ""
        entries = element.child("Parameter").all("Entry")  # _factor checked it is there
        entry = entries[table.last_entry(key)]
        located = entry.child("ProbTable") or entry
        raise self.error(
            f"the distribution of '{child}'{given} sums to {float(sums[bad[0]]):.12g}, not 1"
            + (f" ({bad.size - 1} more rows too)" if bad.size > 1 else ""),
            located,
            f"each distribution must add up to 1 within {TOLERANCES.typed}",
        )

    def _describe(self, parents: list[str], digits: list[int]) -> str:
        if not parents:
            return "no parents"
        return ", ".join(
            f"{p}={self.variables[p].values[d]}" for p, d in zip(parents, digits, strict=True)
        )

    # -- joint arrays ----------------------------------------------------------------
    def one_per_variable(
        self, factors: list[Factor], children: list[str], section: str
    ) -> list[Factor]:
        """Exactly one factor per child, in an order where parents come first."""
        by_child: dict[str, Factor] = {}
        for factor in factors:
            if factor.child in by_child:
                raise self.error(
                    f"'{factor.child}' has two <CondProb> in <{section}>", factor.element
                )
            by_child[factor.child] = factor
        for child in children:
            if child not in by_child:
                raise self.error(f"<{section}> has no <CondProb> for '{child}'", self.root)
        ordered: list[Factor] = []
        done: set[str] = set()
        pending = [by_child[c] for c in children]
        while pending:
            ready = [f for f in pending if all(p not in by_child or p in done for p in f.parents)]
            if not ready:
                raise self.error(
                    f"the <CondProb>s of <{section}> depend on each other in a cycle",
                    pending[0].element,
                )
            for factor in ready:
                ordered.append(factor)
                done.add(factor.child)
                pending.remove(factor)
        return ordered

    def product(
        self, start: dict[str, np.ndarray], factors: list[Factor], what: str
    ) -> tuple[dict[str, np.ndarray], np.ndarray]:
        """Expand assignments through factors, warning once about missing parent rows."""
        digits, prob = start, np.ones(len(next(iter(start.values()))))
        for factor in factors:
            missing = missing_rows(digits, factor.table, factor.parents)
            if missing.size:
                config = [int(digits[p][missing[0]]) for p in factor.parents]
                self.warn(
                    f"{what}: no distribution of '{factor.child}' given "
                    f"{self._describe(factor.parents, config)}"
                    + (f" ({missing.size - 1} more combinations)" if missing.size > 1 else ""),
                    factor.element,
                    "SARSOP rejects such a file ('missing transitions')",
                )
            digits, prob = expand(digits, prob, factor.table, factor.parents, factor.child)
        return digits, prob

    def flat(self, digits: dict[str, np.ndarray], names: list[str]) -> np.ndarray:
        """Flat (last fastest) index of the joint value of ``names``."""
        index = np.zeros(len(digits[SOURCE]), dtype=np.int64)
        for name in names:
            index = index * self.variables[name].size + digits[name]
        return index

    def state_digits(self, names: list[str], n_states: int) -> dict[str, np.ndarray]:
        """``{state variable name: value index}`` of every flat state, plus its index."""
        sizes = [self.variables[n].size for n in names]
        digits = np.unravel_index(np.arange(n_states), sizes) if names else ()
        out = {name: d.astype(np.int64) for name, d in zip(names, digits, strict=True)}
        out[SOURCE] = np.arange(n_states)
        return out


def _is_float(token: str) -> bool:
    try:
        float(token)
    except ValueError:
        return False
    return True


def build_arrays(reader: PomdpxReader) -> dict:
    """T, O, R, b0 and the spaces' declarations from a reader whose header is read."""
    prev = [p.name for p, _ in reader.state_vars]
    curr = [c.name for _, c in reader.state_vars]
    observed_prev = {p.name for p, _ in reader.state_vars if p.observed}
    obs = [o.name for o in reader.obs_vars]
    action = reader.action.name
    n_s = int(np.prod([reader.variables[n].size for n in prev]))
    n_a = reader.action.size
    n_z = int(np.prod([reader.variables[n].size for n in obs])) if obs else 1

    b0_factors = reader.one_per_variable(
        reader.factors("InitialStateBelief", set(prev), observed_prev), prev, "InitialStateBelief"
    )
    t_factors = reader.one_per_variable(
        reader.factors("StateTransitionFunction", set(curr), {action, *prev, *curr}),
        curr,
        "StateTransitionFunction",
    )
    o_factors = reader.one_per_variable(
        reader.factors("ObsFunction", set(obs), {action, *curr}), obs, "ObsFunction"
    )
    rewards = reader.factors(
        "RewardFunction",
        {n for n, v in reader.variables.items() if v.kind == "reward"},
        {action, *prev, *curr, *obs},
    )

    digits, prob = reader.product(
        {SOURCE: np.zeros(1, dtype=np.int64)}, b0_factors, "initial belief"
    )
    b0 = np.bincount(reader.flat(digits, prev), weights=prob, minlength=n_s)

    T, O = [], []
    for a in range(n_a):
        start = reader.state_digits(prev, n_s)
        start[action] = np.full(n_s, a)
        digits, prob = reader.product(
            start, t_factors, f"transitions of action '{reader.action.values[a]}'"
        )
        T.append(
            sp.csr_matrix((prob, (digits[SOURCE], reader.flat(digits, curr))), shape=(n_s, n_s))
        )
        start = reader.state_digits(curr, n_s)
        start[action] = np.full(n_s, a)
        if obs:
            digits, prob = reader.product(
                start, o_factors, f"observations of action '{reader.action.values[a]}'"
            )
            O.append(
                sp.csr_matrix((prob, (digits[SOURCE], reader.flat(digits, obs))), shape=(n_s, n_z))
            )
        else:
            O.append(sp.csr_matrix(np.ones((n_s, 1))))
    R = np.zeros((n_s, n_a))
    for factor in rewards:
        for a in range(n_a):
            R[:, a] += _expected_reward(reader, factor, a, T[a], O[a], prev, curr, obs, n_s)
    return {"T": T, "O": O, "R": R, "b0": b0}


def _expected_reward(
    reader: PomdpxReader,
    factor: Factor,
    a: int,
    T: sp.csr_matrix,
    O: sp.csr_matrix,
    prev: list[str],
    curr: list[str],
    obs: list[str],
    n_s: int,
) -> np.ndarray:
    """One Func's contribution to ``R(:, a)``: its value, in expectation over s' and z."""
    action = reader.action.name
    if all(p == action or p in prev for p in factor.parents):
        digits = reader.state_digits(prev, n_s)
        weight = np.ones(n_s)
    elif not any(p in obs for p in factor.parents):
        s, s2, weight = coo_arrays(T)
        digits = {k: v[s] for k, v in reader.state_digits(prev, n_s).items() if k != SOURCE}
        digits.update({k: v[s2] for k, v in reader.state_digits(curr, n_s).items() if k != SOURCE})
        digits[SOURCE] = s
    else:
        s, s2, z, weight = support_triples(T, O)
        digits = {k: v[s] for k, v in reader.state_digits(prev, n_s).items() if k != SOURCE}
        digits.update({k: v[s2] for k, v in reader.state_digits(curr, n_s).items() if k != SOURCE})
        sizes = [reader.variables[n].size for n in obs]
        digits.update(
            zip(obs, (d.astype(np.int64) for d in np.unravel_index(z, sizes)), strict=True)
        )
        digits[SOURCE] = s
    digits[action] = np.full(len(digits[SOURCE]), a)
    table = factor.table
    key = table.parent_key([digits[p] for p in factor.parents], len(digits[SOURCE]))
    values = np.zeros(key.size)
    if table.row_keys.size:
        at = np.minimum(np.searchsorted(table.row_keys, key), table.row_keys.size - 1)
        found = table.row_keys[at] == key
        values[found] = table.values[at[found]]
    return np.bincount(digits[SOURCE], weights=weight * values, minlength=n_s)
