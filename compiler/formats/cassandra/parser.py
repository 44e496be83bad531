"""Token-level parser of Cassandra ``.pomdp`` files (the whole grammar of pomdp-solve).

The file is a token stream: newlines mean nothing, so a matrix may span lines or share its
header's line. One regular expression splits the text into tokens; line and column are
recovered from the token's position only when an error or warning needs them (a second scan),
which keeps the 19 MB RockSample_7_8 fast to read.

Semantics follow pomdp-solve's ``parser.y``: integers are 0-based positions (valid even when
names were declared), ``*`` is every value, later statements overwrite earlier ones entry by
entry (:mod:`compiler.formats.cassandra.tables`), ``reset`` sets a row to the start belief,
``O`` is indexed by the end state, and rewards given per ``(s, a, s', z)`` are folded into
``R(s, a)``.

Why this module is long: the grammar is one recursive-descent class whose productions call one
another; its tokens live in :mod:`compiler.formats.cassandra.lexer` and its tables in
:mod:`compiler.formats.cassandra.tables`.

Examples
--------
>>> p = CassandraParser("discount: 0.9 states: 2 actions: a observations: 1 T: a identity "
...                     "O: * : * : 0 1.0 R: a : 1 : * : * 5", "demo.pomdp")
>>> raw = p.parse()
>>> raw.states, raw.discount, raw.R.ravel().tolist()
(['s0', 's1'], 0.9, [0.0, 5.0])
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from compiler.errors import Location, ModelFileError, PomdpcWarning, did_you_mean
from compiler.formats.cassandra.lexer import (
    END,
    KEYWORDS,
    NAME,
    PROBABILITY,
    is_number,
    is_probability,
    locate,
    tokenize,
)
from compiler.formats.cassandra.tables import ALL, ProbabilityTable, RewardTable
from compiler.ir.check import TOLERANCES, off_one, row_sum_message, row_sums
from compiler.ir.limits import LimitError, check_nonzeros, check_space_size

#: how a space's elements are named when the file gives only a count
COUNT_PREFIX = {"states": "s", "actions": "a", "observations": "o"}


@dataclass
class RawModel:
    """What a ``.pomdp`` file says, before it becomes a :class:`~compiler.ir.model.Model`."""

    states: list[str]
    actions: list[str]
    observations: list[str]
    T: list[sp.csr_matrix]
    O: list[sp.csr_matrix]
    R: np.ndarray
    b0: np.ndarray
    discount: float
    sense: str
    counts: list[str]
    mdp: bool
    warnings: list[PomdpcWarning] = field(default_factory=list)


class CassandraParser:
    """Parse the text of one ``.pomdp`` file.

    Parameters
    ----------
    text : str
        The file's content.
    path : str
        The file name used in error locations.
    """

    def __init__(self, text: str, path: str):
        self.text = text
        self.path = path
        self.tokens = tokenize(text)
        self.n_tokens = len(self.tokens)
        self.tokens += [END, END, END, END]
        self.i = 0
        self.statements: list[int] = []  # first token of each T/O/R statement
        self.warnings: list[PomdpcWarning] = []
        self.discount: float | None = None
        self.sense: str | None = None
        self.names: dict[str, list[str]] = {}
        self.lookup: dict[str, dict[str, int]] = {}
        self.declared_at: dict[str, int] = {}
        self.counts: list[str] = []
        self.b0: np.ndarray | None = None
        self.start_at: int | None = None
        self.resets: list[tuple[int, int, int]] = []  # (action, state, statement)
        self.written = 0  # entries wildcard statements wrote so far (see _count_writes)
        self.T: ProbabilityTable | None = None
        self.O: ProbabilityTable | None = None
        self.R: RewardTable | None = None
        self.mdp = False
        self._preamble = {
            "discount": self._discount,
            "values": self._values,
            "states": self._space,
            "actions": self._space,
            "observations": self._space,
            "start": self._start,
            "T": self._transition,
            "O": self._observation,
            "R": self._reward,
        }

    # -- locations and messages ------------------------------------------------------
    def location(self, token_index: int) -> Location:
        """File, line and column of token number ``token_index`` (end of file past the end)."""
        return locate(self.text, self.path, token_index, self.n_tokens)

    def error(self, message: str, at: int, hint: str | None = None) -> ModelFileError:
        """A located :class:`ModelFileError` at token ``at`` (to be raised)."""
        if hint is None and self.tokens[at][:1] in (".", "+", "-") and at < self.n_tokens:
            if re.match(r"[+-]?\.\d", self.tokens[at]):
                hint = "numbers need a digit before the point: write 0.5, not .5"
        return ModelFileError(message, self.location(at), hint)

    def warn(self, message: str, at: int, hint: str | None = None) -> None:
        """Record a located warning (the reader emits them once the file is read)."""
        self.warnings.append(PomdpcWarning(message, self.location(at), hint))

    def _describe(self, at: int) -> str:
        token = self.tokens[at]
        return "the end of the file" if token == END else f"'{token}'"

    def _expect_colon(self, at: int, after: str) -> None:
        if self.tokens[at] != ":":
            raise self.error(f"expected ':' after '{after}', found {self._describe(at)}", at)

    # -- driver ----------------------------------------------------------------------
    def parse(self) -> RawModel:
        """Read every statement and return the resolved :class:`RawModel`."""
        tokens = self.tokens
        while self.i < self.n_tokens:
            token = tokens[self.i]
            if (token == "T" or token == "O") and self._single_entries(token):
                continue
            handler = self._preamble.get(token)
            if handler is None:
                raise self._unexpected(self.i)
            handler()
        if self.discount is None:
            raise self.error("missing 'discount:'", 0, "add a line such as 'discount: 0.95'")
        self._freeze()
        return self._finish()

    def _single_entries(self, kind: str) -> bool:
        """Fast path: consume a run of plain ``T: a : s : s' p`` and ``O: a : s' : z p``.

        Big generated files (RockSample) are hundreds of thousands of such lines; anything
        else (wildcards, rows, a bad token) is left to the general, checking parser.
        Returns False when the statement at hand is not of that shape.
        """
        if self.T is None:
            return False
        tokens, i, start = self.tokens, self.i, self.i
        actions, states = self.lookup["actions"], self.lookup["states"]
        columns = {"T": states, "O": None if self.mdp else self.lookup["observations"]}
        appends = {"T": self.T.entry_lists(), "O": self.O.entry_lists()}
        statements = self.statements
        probability = PROBABILITY.match
        while (
            columns.get(kind) is not None
            and tokens[i + 1] == ":"
            and tokens[i + 3] == ":"
            and tokens[i + 5] == ":"
            and tokens[i + 7] != ":"
        ):
            a = actions.get(tokens[i + 2], ALL)
            r = states.get(tokens[i + 4], ALL)
            c = columns[kind].get(tokens[i + 6], ALL)
            value = tokens[i + 7]
            if a == ALL or r == ALL or c == ALL or probability(value) is None:
                break
            add_a, add_r, add_c, add_v, add_seq = appends[kind]
            add_a(a)
            add_r(r)
            add_c(c)
            add_v(float(value))
            add_seq(2 * len(statements) + 1)
            statements.append(i)
            i += 8
            kind = tokens[i]
        self.i = i
        return i > start

    def _unexpected(self, at: int) -> ModelFileError:
        token = self.tokens[at]
        if is_number(token):
            return self.error(
                f"unexpected number {token} where a statement should begin",
                at,
                "the row or matrix before it may have too many values",
            )
        statements = ["discount:", "values:", "states:", "actions:", "observations:"]
        statements += ["start:", "T:", "O:", "R:"]
        if token == ":" and at > 0 and NAME.match(self.tokens[at - 1]):
            # a misspelt keyword: a name list before it swallowed it as one more name
            word = self.tokens[at - 1]
            return self.error(
                f"unknown statement '{word}:'", at - 1, did_you_mean(word + ":", statements)
            )
        return self.error(
            f"unexpected {self._describe(at)} where a statement should begin",
            at,
            did_you_mean(token + ":", statements) if token[:1].isalpha() else None,
        )

    # -- preamble --------------------------------------------------------------------
    def _once(self, key: str) -> int:
        at = self.i
        if key in self.declared_at:
            first = self.location(self.declared_at[key])
            raise self.error(f"'{key}:' is given twice", at, f"first given at line {first.line}")
        self.declared_at[key] = at
        self._expect_colon(at + 1, key)
        self.i = at + 2
        return at

    def _discount(self) -> None:
        self._once("discount")
        token = self.tokens[self.i]
        if not is_number(token):
            raise self.error(
                f"expected a number after 'discount:', found {self._describe(self.i)}", self.i
            )
        value = float(token)
        if not 0.0 <= value <= 1.0:
            raise self.error(f"discount {token} is outside [0, 1]", self.i)
        if value == 1.0:
            self.warn(
                "discount 1.0: SARSOP and point-based solvers need a discount below 1",
                self.i,
                "use a discount such as 0.99 to solve it with pomdpc or SARSOP",
            )
        self.discount = value
        self.i += 1

    def _values(self) -> None:
        self._once("values")
        token = self.tokens[self.i]
        if token in ("reward", "rewards"):
            self.sense = "reward"
        elif token in ("cost", "costs"):
            self.sense = "cost"
        else:
            raise self.error(
                f"expected 'reward' or 'cost' after 'values:', found {self._describe(self.i)}",
                self.i,
            )
        if token.endswith("s"):
            self.warn(
                f"'values: {token}' is not in the grammar (pomdp-solve rejects it); "
                f"read as '{token[:-1]}'",
                self.i,
                f"write 'values: {token[:-1]}'",
            )
        self.i += 1

    def _space(self) -> None:
        key = self.tokens[self.i]
        if self.T is not None or self.b0 is not None:
            raise self.error(
                f"'{key}:' must come before 'start:' and the first T:, O: or R: statement",
                self.i,
            )
        self._once(key)
        tokens, first = self.tokens, self.i
        if tokens[first].isdigit():
            count = int(tokens[first])
            if count < 1:
                raise self.error(f"'{key}:' needs at least one element", first)
            self._check_size(key, count, first - 2)  # before the names are made
            names = [f"{COUNT_PREFIX[key]}{k}" for k in range(count)]
            self.counts.append(key)
            self.i = first + 1
        else:
            end = first
            while tokens[end][:1].isalpha() and tokens[end] not in KEYWORDS:
                if not NAME.match(tokens[end]):
                    raise self.error(
                        f"illegal name '{tokens[end]}' in '{key}:'",
                        end,
                        "names start with a letter and hold only letters, digits, '_' and '-'",
                    )
                end += 1
            if end == first:
                raise self.error(
                    f"expected a count or names after '{key}:', found {self._describe(first)}",
                    first,
                    "names start with a letter and hold only letters, digits, '_' and '-'",
                )
            names = tokens[first:end]
            self._check_size(key, len(names), first - 2)
            self.i = end
            seen: dict[str, int] = {}
            for k, name in enumerate(names):
                if name in seen:
                    raise self.error(f"'{name}' is declared twice in '{key}:'", first + k)
                seen[name] = k
        self.names[key] = names
        lookup = {name: k for k, name in enumerate(names)}
        lookup.update({str(k): k for k in range(len(names))})
        lookup["*"] = ALL
        self.lookup[key] = lookup

    def _freeze(self) -> None:
        """Called before the first start/T/O/R statement: the spaces are then fixed."""
        if self.T is not None:
            return
        for key in ("states", "actions"):
            if key not in self.names:
                raise self.error(f"missing '{key}:' before {self._describe(self.i)}", self.i)
        if "observations" not in self.names:
            # no observations: an MDP, the state is observed
            self.mdp = True
            self.names["observations"] = list(self.names["states"])
            self.lookup["observations"] = dict(self.lookup["states"])
        n_s, n_a = len(self.names["states"]), len(self.names["actions"])
        n_z = len(self.names["observations"])
        # the tables keep per-(action, state) bookkeeping and a dense |A| x |S| reward base
        self._check_nonzeros(
            n_a * max(n_s, n_z),
            f"{n_s:,} states and {n_z:,} observations x {n_a:,} actions: the tables would hold",
            self.declared_at.get("actions", self.i),
        )
        self.T = ProbabilityTable(n_a, n_s, n_s)
        self.O = ProbabilityTable(n_a, n_s, n_z)
        self.R = RewardTable(n_a, n_s, n_z)

    # -- references and numbers ------------------------------------------------------
    def _ref(self, key: str, at: int) -> int:
        token = self.tokens[at]
        index = self.lookup[key].get(token)
        if index is not None:
            return index
        what = key[:-1]
        if token.isdigit():
            raise self.error(
                f"{what} index {token} is out of range ({len(self.names[key])} {key}: "
                f"0..{len(self.names[key]) - 1})",
                at,
            )
        if token[:1].isalpha() and token not in KEYWORDS:
            raise self.error(f"unknown {what} '{token}'", at, did_you_mean(token, self.names[key]))
        raise self.error(f"expected a {what} (name, index or '*'), found {self._describe(at)}", at)

    def _numbers(self, at: int, count: int, what: str, *, signed: bool) -> np.ndarray:
        chunk = self.tokens[at : at + count]
        check = is_number if signed else is_probability
        for k, token in enumerate(chunk):
            if not check(token):
                if not signed and is_number(token):
                    raise self.error(f"probability {token} in {what} has a sign", at + k)
                raise self.error(
                    f"{what}: expected {count} {'numbers' if signed else 'probabilities'}, "
                    f"found {k} before {self._describe(at + k)}",
                    at + k,
                )
        return np.array(chunk, dtype=np.float64)

    def _probability(self, at: int, what: str) -> float:
        token = self.tokens[at]
        if is_probability(token):
            return float(token)
        if is_number(token):
            raise self.error(f"probability {token} in {what} has a sign", at)
        raise self.error(f"expected a probability for {what}, found {self._describe(at)}", at)

    # -- start belief ----------------------------------------------------------------
    def _start(self) -> None:
        at = self.i
        if self.b0 is not None:
            first = self.location(self.start_at or 0)
            raise self.error("the start belief is given twice", at, f"first at line {first.line}")
        self._freeze()
        self.start_at = at
        tokens, n_s = self.tokens, len(self.names["states"])
        mode = tokens[at + 1]
        if mode in ("include", "exclude"):
            self._expect_colon(at + 2, f"start {mode}")
            i = first = at + 3
            chosen = np.zeros(n_s, dtype=bool)
            while (
                tokens[i]
                and tokens[i] not in KEYWORDS
                and tokens[i] != "*"
                and (tokens[i][0].isalpha() or tokens[i].isdigit())
            ):
                chosen[self._ref("states", i)] = True
                i += 1
            if i == first:
                raise self.error(f"expected states after 'start {mode}:'", i)
            if mode == "exclude":
                chosen = ~chosen
            if not chosen.any():
                raise self.error("'start exclude:' excludes every state", at)
            self.b0 = chosen / chosen.sum()
            self.i = i
            return
        self._expect_colon(at + 1, "start")
        i = at + 2
        token = tokens[i]
        if token == "uniform":
            self.b0 = np.full(n_s, 1.0 / n_s)
            self.i = i + 1
            return
        if token[:1].isalpha() and token not in KEYWORDS:
            self.b0 = np.zeros(n_s)
            self.b0[self._ref("states", i)] = 1.0
            self.i = i + 1
            return
        if n_s > 1 and token.isdigit() and not is_number(tokens[i + 1]):
            self.warn(
                f"'start: {token}' read as the single state {token} (pomdp-solve and SARSOP "
                "reject this form)",
                i,
                f"write 'start include: {token}'",
            )
            self.b0 = np.zeros(n_s)
            self.b0[self._ref("states", i)] = 1.0
            self.i = i + 1
            return
        self.b0 = self._numbers(i, n_s, "'start:'", signed=False)
        self.i = i + n_s
        self._check_start(i)

    def _check_start(self, at: int) -> None:
        total = float(self.b0.sum())
        if off_one(total, TOLERANCES.typed):  # a typed-in file: 1e-5 like pomdp-solve, SARSOP
            raise self.error(f"the start belief sums to {total!r}, not 1", at)
        if off_one(total, TOLERANCES.exact):  # beyond float rounding: renormalise, warn
            self.warn(
                f"the start belief sums to {total:.9g}; renormalised to 1",
                at,
                "SARSOP aborts on such a belief ('min_ratio > 1'); write normalised values",
            )
            self.b0 = self.b0 / total

    # -- T, O, R ---------------------------------------------------------------------
    def _begin(self, key: str) -> tuple[int, int]:
        self._freeze()
        at = self.i
        self._expect_colon(at + 1, key)
        statement = len(self.statements)
        self.statements.append(at)
        return at, statement

    def _transition(self) -> None:
        self._probabilities("T")

    def _observation(self) -> None:
        if self.mdp:
            raise self.error("an O: statement in a file without 'observations:'", self.i)
        self._probabilities("O")

    def _probabilities(self, kind: str) -> None:
        """``T:`` or ``O:``: an entry, a row (or ``uniform``/``reset``) or a whole matrix."""
        at, k = self._begin(kind)
        tokens = self.tokens
        table = self.T if kind == "T" else self.O
        col_key = "states" if kind == "T" else "observations"
        n_s, n_c = len(self.names["states"]), len(self.names[col_key])
        a = self._ref("actions", at + 2)
        if tokens[at + 3] != ":":  # T: a  (matrix | uniform | identity)
            i = at + 3
            mode = tokens[i]
            if mode == "uniform":
                self._count_writes(a, ALL, n_c, at)
                table.set_block(a, ALL, ALL, 1.0 / n_c, k)
                self.i = i + 1
            elif mode == "identity" and kind == "T":
                self._count_writes(a, ALL, 1, at)
                diagonal = np.arange(n_s)
                table.set_matrix(a, diagonal, diagonal, np.ones(n_s), k)
                self.i = i + 1
            elif mode in ("identity", "reset"):
                raise self.error(f"'{mode}' is not allowed here in a {kind}: statement", i)
            else:
                self._matrix(table, a, i, n_s, n_c, k, f"the {kind} matrix")
            return
        s = self._ref("states", at + 4)
        if tokens[at + 5] != ":":  # T: a : s  (row | uniform | reset)
            i = at + 5
            mode = tokens[i]
            if mode == "uniform":
                self._count_writes(a, s, n_c, at)
                table.set_block(a, s, ALL, 1.0 / n_c, k)
                self.i = i + 1
            elif mode == "reset" and kind == "T":
                self._count_writes(a, s, n_s, at)  # a reset row is the (dense) start belief
                self.resets.append((a, s, k))
                self.i = i + 1
            elif mode in ("identity", "reset"):
                raise self.error(f"'{mode}' is not allowed here in a {kind}: statement", i)
            else:
                row = self._numbers(i, n_c, f"the {kind} row", signed=False)
                self._count_writes(a, s, int(np.count_nonzero(row)), at)
                table.set_row(a, s, row, k)
                self.i = i + n_c
            return
        c = self._ref(col_key, at + 6)
        if ALL in (a, s, c):
            self._count_writes(a, s, n_c if c == ALL else 1, at)
        table.set_block(a, s, c, self._probability(at + 7, kind), k)
        self.i = at + 8

    def _matrix(
        self, table: ProbabilityTable, a: int, at: int, n_rows: int, n_cols: int, k: int, what: str
    ) -> None:
        values = self._numbers(at, n_rows * n_cols, what, signed=False).reshape(n_rows, n_cols)
        rows, cols = np.nonzero(values)
        table.set_matrix(a, rows, cols, values[rows, cols], k)
        self.i = at + n_rows * n_cols

    def _reward(self) -> None:
        at, k = self._begin("R")
        tokens, table = self.tokens, self.R
        n_s, n_z = len(self.names["states"]), len(self.names["observations"])
        a = self._ref("actions", at + 2)
        self._expect_colon(at + 3, "the action of R:")
        s = self._ref("states", at + 4)
        if tokens[at + 5] != ":":  # R: a : s  then a |S| x |Z| matrix
            values = self._numbers(at + 5, n_s * n_z, "the R matrix", signed=True)
            table.set_matrix(a, s, values.reshape(n_s, n_z), k)
            self.i = at + 5 + n_s * n_z
            return
        s2 = self._ref("states", at + 6)
        if tokens[at + 7] != ":":  # R: a : s : s'  then one value per observation
            table.set_row(a, s, s2, self._numbers(at + 7, n_z, "the R row", signed=True), k)
            self.i = at + 7 + n_z
            return
        z = self._ref("observations", at + 8)
        token = tokens[at + 9]
        if not is_number(token):
            raise self.error(f"expected a reward, found {self._describe(at + 9)}", at + 9)
        table.set(a, s, s2, z, float(token), k)
        self.i = at + 10

    # -- size limits (compiler.ir.limits), checked before anything of that size is made ----
    def _check_size(self, key: str, count: int, at: int) -> None:
        """Refuse a ``states:``/``actions:``/``observations:`` count over ``max_states``."""
        try:
            check_space_size(count, 1, key.removesuffix("s"))
        except LimitError as exc:
            raise exc.located(self.location(at)) from None

    def _check_nonzeros(self, count: int, what: str, at: int) -> None:
        try:
            check_nonzeros(count, what)
        except LimitError as exc:
            raise exc.located(self.location(at)) from None

    def _count_writes(self, a: int, s: int, per_row: int, at: int) -> None:
        """Count the entries a wildcard statement writes (``per_row`` in each selected row).

        The count is cumulative, so many statements that each fit cannot together pass
        ``max_nonzeros``; single entries are not counted (the file's length bounds them).
        """
        n_actions = self.T.shape[0] if a == ALL else 1
        n_rows = len(self.names["states"]) if s == ALL else 1
        self.written += n_actions * n_rows * per_row
        self._check_nonzeros(self.written, "the statements so far would write", at)

    # -- resolution ------------------------------------------------------------------
    def _finish(self) -> RawModel:
        n_s = len(self.names["states"])
        if self.b0 is None:
            self.b0 = np.full(n_s, 1.0 / n_s)  # no start: uniform
        for a, s, k in self.resets:
            self.T.set_row(a, s, self.b0, k)
        T = self.T.build()
        if self.mdp:
            O = [sp.identity(n_s, format="csr") for _ in T]
        else:
            O = self.O.build()
        self._check_rows("T", self.T, T, "states")
        if not self.mdp:
            self._check_rows("O", self.O, O, "observations")
        R = self.R.fold(T, O)
        if self.sense == "cost":
            R = -R
        return RawModel(
            states=self.names["states"],
            actions=self.names["actions"],
            observations=self.names["observations"],
            T=T,
            O=O,
            R=R,
            b0=self.b0,
            discount=float(self.discount),
            sense=self.sense or "reward",
            counts=self.counts,
            mdp=self.mdp,
            warnings=self.warnings,
        )

    def _check_rows(
        self, kind: str, table: ProbabilityTable, matrices: list[sp.csr_matrix], cols: str
    ) -> None:
        states, actions = self.names["states"], self.names["actions"]
        empty: dict[int, list[int]] = {}
        for a, matrix in enumerate(matrices):
            sums = row_sums(matrix)
            bad = np.flatnonzero(off_one(sums, TOLERANCES.typed) & (sums != 0.0))
            if bad.size:
                s = int(bad[0])
                k = table.last_statement(a, s)
                more = f" ({bad.size - 1} more rows of this action too)" if bad.size > 1 else ""
                raise self.error(
                    row_sum_message(kind, actions[a], states[s], float(sums[s])) + more,
                    self.statements[k],
                    f"the probabilities over {cols} must add up to 1 "
                    f"(tolerance {TOLERANCES.typed})",
                )
            for s in np.flatnonzero(sums == 0.0):
                empty.setdefault(int(s), []).append(a)
        if not empty:
            return
        shown = ", ".join(
            f"'{states[s]}'"
            + ("" if len(acts) == len(actions) else " (" + " ".join(actions[a] for a in acts) + ")")
            for s, acts in list(empty.items())[:5]
        )
        more = f" and {len(empty) - 5} more" if len(empty) > 5 else ""
        what = "no outgoing transitions" if kind == "T" else "no observation distribution"
        self.warn(
            f"{len(empty)} state(s) have {what} (empty {kind} rows): {shown}{more}",
            self.declared_at["states"],
            "SARSOP rejects such a file ('Bad probability sum'); give each state a row "
            "(a self-loop if it is terminal)",
        )
