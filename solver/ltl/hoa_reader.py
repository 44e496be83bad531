"""HOA v1 (Hanoi Omega-Automata) reader: text to a general automaton, errors at line:column.

The grammar is the specification's (https://adl.github.io/hoaf/): a header (``HOA:``,
``States:``, ``Start:``, ``AP:``, ``Alias:``, ``Acceptance:``, ``acc-name:``, ``tool:``,
``name:``, ``properties:`` and any other ``header-name:``), ``--BODY--``, ``State:`` lines
with optional state labels, names and acceptance signatures, edges with explicit labels
(Boolean expressions over AP indices, ``t``, ``f`` and ``@aliases``) or implicit labels
(``2^|AP|`` edges in letter order), conjunctive targets (``2&3``, alternation), and
``--END--``. Nested ``/* comments */`` are blanked before parsing, so columns stay right.

Labels and acceptance are kept as small expression trees; state labels and state acceptance
signatures are folded into the edges (the transition-based semantics of the specification),
while the signatures written on ``State:`` lines are kept too, so a state-based automaton
reads back state-based (:func:`solver.ltl.hoa.to_rabin`).

Example
-------
>>> aut = read_hoa('''HOA: v1 States: 1 Start: 0 AP: 1 "a" Acceptance: 1 Inf(0)
... --BODY-- State: 0 [0] 0 {0} [!0] 0 --END--''')
>>> aut.propositions, aut.num_states, [sorted(e.marks) for e in aut.edges]
(('a',), 1, [[0], []])
>>> read_hoa('HOA: v1 Acceptance: 1 Inf(0) --BODY-- State: 0 [@x] 0 --END--')
Traceback (most recent call last):
...
solver.ltl.hoa_automaton.HoaError: hoa:1:49: error: unknown alias '@x' (nothing is defined here)
"""

from __future__ import annotations

import lark

from compiler.errors import Location, did_you_mean
from solver.ltl.hoa_automaton import (
    Acceptance,
    HoaAutomaton,
    HoaEdge,
    HoaError,
    Label,
    letter_label,
)

GRAMMAR = r"""
start: automaton+
automaton: header "--BODY--" body "--END--"
header: HOA IDENTIFIER header_item*
?header_item: STATES INT -> states
    | START state_conj -> start_states
    | AP INT STRING* -> ap
    | ALIAS ANAME label_expr -> alias
    | ACCEPTANCE INT acc_or -> acceptance
    | ACCNAME IDENTIFIER acc_param* -> acc_name
    | TOOL STRING STRING? -> tool
    | NAME STRING -> name
    | PROPERTIES IDENTIFIER* -> properties
    | HEADERNAME misc* -> other
?acc_param: BOOLEAN_T | BOOLEAN_F | INT | IDENTIFIER
?misc: BOOLEAN_T | BOOLEAN_F | INT | STRING | IDENTIFIER
state_conj: INT ("&" INT)*
?label_expr: label_and | label_expr "|" label_and -> l_or
?label_and: label_not | label_and "&" label_not -> l_and
?label_not: label_atom | "!" label_not -> l_not
?label_atom: BOOLEAN_T -> l_true
    | BOOLEAN_F -> l_false
    | INT -> l_ap
    | ANAME -> l_alias
    | "(" label_expr ")"
?acc_or: acc_and | acc_or "|" acc_and -> a_or
?acc_and: acc_atom | acc_and "&" acc_atom -> a_and
?acc_atom: FIN "(" NEG? INT ")" -> a_set
    | INF "(" NEG? INT ")" -> a_set
    | BOOLEAN_T -> a_true
    | BOOLEAN_F -> a_false
    | "(" acc_or ")"
body: state*
state: STATE label? INT STRING? acc_sig? edge*
edge: label? state_conj acc_sig?
label: "[" label_expr "]"
acc_sig: "{" INT* "}"
NEG: "!"
FIN: "Fin"
INF: "Inf"
BOOLEAN_T: "t"
BOOLEAN_F: "f"
HOA.2: "HOA:"
STATES.2: "States:"
START.2: "Start:"
AP.2: "AP:"
ALIAS.2: "Alias:"
ACCEPTANCE.2: "Acceptance:"
ACCNAME.2: "acc-name:"
TOOL.2: "tool:"
NAME.2: "name:"
PROPERTIES.2: "properties:"
STATE.2: "State:"
HEADERNAME.2: /[a-zA-Z_][0-9a-zA-Z_-]*:/
IDENTIFIER: /[a-zA-Z_][0-9a-zA-Z_-]*/
ANAME: /@[0-9a-zA-Z_-]+/
INT: /0|[1-9][0-9]*/
STRING: /"([^"\\]|\\.)*"/
%ignore /[ \t\r\n]+/
"""

_PARSER = lark.Lark(GRAMMAR, parser="lalr", maybe_placeholders=False, propagate_positions=True)


def _string(token: lark.Token) -> str:
    """The value of a C-like double-quoted string."""
    out = []
    text = str(token)[1:-1]
    i = 0
    while i < len(text):
        if text[i] == "\\" and i + 1 < len(text):
            i += 1
            out.append({"n": "\n", "t": "\t"}.get(text[i], text[i]))
        else:
            out.append(text[i])
        i += 1
    return "".join(out)


def blank_comments(text: str, source: str = "hoa") -> str:
    """``text`` with every (nested) ``/* ... */`` comment turned into spaces, newlines kept.

    Example
    -------
    >>> blank_comments('a /* b /* c */ d */ "/*" e')
    'a                   "/*" e'
    """
    chars = list(text)
    depth, i, opened = 0, 0, 0
    in_string = False
    while i < len(chars):
        pair = text[i : i + 2]
        if depth == 0 and in_string:
            if text[i] == "\\":
                i += 2
                continue
            in_string = text[i] != '"'
        elif depth == 0 and text[i] == '"':
            in_string = True
        elif pair == "/*":
            depth, opened = depth + 1, opened if depth else i
            chars[i] = chars[i + 1] = " "
            i += 2
            continue
        elif depth and pair == "*/":
            depth -= 1
            chars[i] = chars[i + 1] = " "
            i += 2
            continue
        elif depth and text[i] != "\n":
            chars[i] = " "
        i += 1
    if depth:
        line = text.count("\n", 0, opened) + 1
        column = opened - (text.rfind("\n", 0, opened) + 1) + 1
        raise HoaError("unterminated comment", Location(source, line, column))
    return "".join(chars)


def read_hoa_all(text: str, *, source: str = "hoa") -> list[HoaAutomaton]:
    """Every automaton of an HOA v1 stream.

    Parameters
    ----------
    text : str
        One or more automata, each ``HOA: v1 ... --END--``.
    source : str
        The file name used in error locations.

    Returns
    -------
    list of HoaAutomaton

    Raises
    ------
    HoaError
        ``FILE:LINE:COL: error: ...`` for a syntax error or an inconsistent automaton
        (an AP, state, alias or acceptance set that does not exist, a wrong count).
    """
    try:
        tree = _PARSER.parse(blank_comments(text, source))
    except lark.exceptions.UnexpectedToken as err:
        at_end = err.token.type == "$END"
        found = "end of input" if at_end else repr(str(err.token))
        wanted = sorted({_terminal_text(n) for n in err.expected})
        hint = "expected " + ", ".join(wanted[:8]) + (", ..." if len(wanted) > 8 else "")
        line, column = _end(text) if at_end or err.line < 1 else (err.line, err.column)
        raise HoaError(f"unexpected {found}", Location(source, line, column), hint) from None
    except lark.exceptions.UnexpectedCharacters as err:
        char = text[err.pos_in_stream]
        raise HoaError(
            f"unexpected character {char!r}", Location(source, err.line, err.column)
        ) from None
    except lark.exceptions.UnexpectedEOF:
        raise HoaError("unexpected end of input", Location(source, *_end(text))) from None
    return [_Builder(source).automaton(node) for node in tree.children]


def read_hoa(text: str, *, source: str = "hoa") -> HoaAutomaton:
    """The one automaton of an HOA v1 text (a stream of several is an error).

    Example
    -------
    >>> read_hoa('HOA: v1 Start: 0 Acceptance: 0 t --BODY-- State: 0 [t] 0 --END--').start
    ((0,),)
    """
    automata = read_hoa_all(text, source=source)
    if len(automata) != 1:
        raise HoaError(
            f"expected one automaton, found {len(automata)}",
            automata[1].location,
            "use read_hoa_all",
        )
    return automata[0]


#: How a terminal is named in "expected ..." hints.
TERMINAL_TEXT = {
    "INT": "a number",
    "STRING": "a string",
    "IDENTIFIER": "an identifier",
    "ANAME": "an alias",
    "HEADERNAME": "a header",
    "$END": "end of input",
}


def _terminal_text(name: str) -> str:
    if name in TERMINAL_TEXT:
        return TERMINAL_TEXT[name]
    return repr(_PARSER.get_terminal(name).pattern.value)


def _is(node: lark.Tree | lark.Token, rule: str) -> bool:
    return isinstance(node, lark.Tree) and node.data == rule


def _end(text: str) -> tuple[int, int]:
    lines = text.split("\n")
    return len(lines), len(lines[-1]) + 1


#: Header items that may occur more than once.
REPEATABLE = {"Start:", "Alias:", "properties:"}


class _Builder:
    """Walks lark's tree of one automaton, checking it as it goes."""

    def __init__(self, source: str):
        self.source = source
        self.aliases: dict[str, Label] = {}
        self.n_props = 0
        self.n_sets = 0

    def at(self, item: lark.Token | lark.Tree) -> Location:
        if isinstance(item, lark.Token):
            return Location(self.source, item.line or 0, item.column or 0)
        return Location(self.source, item.meta.line, item.meta.column)

    def error(self, message: str, item: lark.Token | lark.Tree, hint: str | None = None):
        return HoaError(message, self.at(item), hint)

    def automaton(self, node: lark.Tree) -> HoaAutomaton:
        header, body = node.children
        version = header.children[1]
        if str(version) != "v1":
            raise self.error(f"unsupported HOA version {str(version)!r}", version, "expected v1")
        seen: dict[str, lark.Token] = {}
        info: dict[str, object] = {"start": [], "properties": set()}
        for item in header.children[2:]:
            keyword = item.children[0]
            key = str(keyword)
            if key in seen and key not in REPEATABLE:
                first = self.at(seen[key])
                raise self.error(f"duplicate header {key!r}", keyword, f"first given at {first}")
            seen[key] = keyword
            self.header_item(item, info)
        if "Acceptance:" not in seen:
            raise self.error("missing header 'Acceptance:'", header)
        states, state_marks, state_names, edges = self.body(body, info)
        return HoaAutomaton(
            propositions=info.get("ap", ()),
            num_states=states,
            start=tuple(info["start"]),
            acceptance_sets=self.n_sets,
            acceptance=info["acceptance"],
            edges=tuple(edges),
            state_marks=tuple(state_marks),
            acc_name=info.get("acc_name", ()),
            tool=info.get("tool", ()),
            name=info.get("name", ""),
            properties=frozenset(info["properties"]),
            state_names=tuple(state_names),
            source=self.source,
            location=self.at(node),
        )

    def header_item(self, item: lark.Tree, info: dict[str, object]) -> None:
        kind, args = item.data, item.children[1:]
        if kind == "states":
            info["states"] = (int(args[0]), args[0])
        elif kind == "start_states":
            info["start"].append(tuple(int(t) for t in args[0].children))
            info.setdefault("start_tokens", []).extend(args[0].children)
        elif kind == "ap":
            count, names = int(args[0]), [_string(t) for t in args[1:]]
            if count != len(names):
                raise self.error(f"'AP: {count}' lists {len(names)} propositions", args[0])
            for i, name in enumerate(names):
                if name in names[:i]:
                    raise self.error(f"proposition {name!r} is listed twice", args[1 + i])
            self.n_props, info["ap"] = count, tuple(names)
        elif kind == "alias":
            name = str(args[0])
            if name in self.aliases:
                raise self.error(f"alias {name!r} is defined twice", args[0])
            self.aliases[name] = self.label(args[1])
        elif kind == "acceptance":
            self.n_sets = int(args[0])
            info["acceptance"] = self.acceptance(args[1])
        elif kind == "acc_name":
            info["acc_name"] = tuple(str(t) for t in args)
        elif kind == "tool":
            info["tool"] = tuple(_string(t) for t in args)
        elif kind == "name":
            info["name"] = _string(args[0])
        elif kind == "properties":
            info["properties"] |= {str(t) for t in args}
        # other header items carry no semantics this reader knows; the specification lets
        # lower-case ones be ignored, and upper-case ones are kept out of the result

    def label(self, node: lark.Tree | lark.Token) -> Label:
        """A label expression; AP indices and aliases are checked here."""
        kind = node.data
        if kind in ("l_or", "l_and"):
            return Label(
                "|" if kind == "l_or" else "&", tuple(self.label(c) for c in node.children)
            )
        if kind == "l_not":
            return Label("!", (self.label(node.children[0]),))
        token = node.children[0]
        if kind == "l_ap":
            index = int(token)
            if index >= self.n_props:
                raise self.error(
                    f"atomic proposition {index} does not exist", token, f"AP: {self.n_props}"
                )
            return Label("ap", index=index)
        if kind == "l_alias":
            if str(token) not in self.aliases:
                hint = did_you_mean(str(token), self.aliases)
                raise self.error(f"unknown alias {str(token)!r}", token, hint)
            return self.aliases[str(token)]
        return Label("t" if kind == "l_true" else "f")

    def acceptance(self, node: lark.Tree) -> Acceptance:
        kind = node.data
        if kind in ("a_or", "a_and"):
            op = "|" if kind == "a_or" else "&"
            return Acceptance(op, tuple(self.acceptance(c) for c in node.children))
        if kind == "a_set":
            index = node.children[-1]
            if int(index) >= self.n_sets:
                raise self.error(
                    f"acceptance set {int(index)} does not exist",
                    index,
                    f"'Acceptance: {self.n_sets}' declares sets 0..{self.n_sets - 1}",
                )
            return Acceptance(
                str(node.children[0]), index=int(index), complemented=len(node.children) == 3
            )
        return Acceptance("t" if kind == "a_true" else "f")

    def marks(self, node: lark.Tree | None) -> frozenset[int]:
        if node is None:
            return frozenset()
        for token in node.children:
            if int(token) >= self.n_sets:
                raise self.error(f"acceptance set {int(token)} does not exist", token)
        return frozenset(int(t) for t in node.children)

    def body(self, body: lark.Tree, info: dict[str, object]):
        declared = info.get("states")
        limit = declared[0] if declared else None
        numbers: list[lark.Token] = list(info.get("start_tokens", []))
        defined: dict[int, lark.Token] = {}
        raw: list[tuple[int, Label | None, frozenset[int], str, list]] = []
        for state in body.children:
            parts = state.children[1:]
            label = self.label(parts.pop(0).children[0]) if _is(parts[0], "label") else None
            number = parts.pop(0)
            name = (
                _string(parts.pop(0)) if parts and getattr(parts[0], "type", "") == "STRING" else ""
            )
            sig = parts.pop(0) if parts and _is(parts[0], "acc_sig") else None
            if int(number) in defined:
                raise self.error(f"state {int(number)} is defined twice", number)
            defined[int(number)] = number
            numbers.append(number)
            edges = [self.edge_parts(e) for e in parts]
            for _, targets, _, _ in edges:
                numbers.extend(targets.children)
            raw.append((int(number), label, self.marks(sig), name, edges))
        n = limit if limit is not None else max((int(t) + 1 for t in numbers), default=0)
        for token in numbers:
            if int(token) >= n:
                raise self.error(f"state {int(token)} does not exist", token, f"States: {n}")
        state_marks = [frozenset()] * n
        names = [""] * n
        edges: list[HoaEdge] = []
        for number, label, marks, name, parts in raw:
            state_marks[number], names[number] = marks, name
            edges.extend(self.edges(number, label, marks, parts))
        return n, state_marks, names if any(names) else [], edges

    def edge_parts(self, edge: lark.Tree):
        parts = list(edge.children)
        label = self.label(parts.pop(0).children[0]) if _is(parts[0], "label") else None
        return label, parts[0], (parts[1] if len(parts) > 1 else None), edge

    def edges(self, number, state_label, state_marks, parts) -> list[HoaEdge]:
        labelled = [p for p in parts if p[0] is not None]
        if labelled and state_label is not None:
            raise self.error(f"state {number} has a label, so its edges may not", labelled[0][3])
        if labelled and len(labelled) != len(parts):
            unlabelled = next(p for p in parts if p[0] is None)
            raise self.error(f"edge of state {number} without a label", unlabelled[3])
        implicit = not labelled and state_label is None and parts
        if implicit and len(parts) != 1 << self.n_props:
            raise self.error(
                f"state {number} has {len(parts)} unlabelled edges",
                parts[0][3],
                f"implicit labels need 2^{self.n_props} = {1 << self.n_props} edges",
            )
        out = []
        for i, (label, targets, sig, node) in enumerate(parts):
            if implicit:
                label = letter_label(i, self.n_props)
            elif label is None:
                label = state_label
            out.append(
                HoaEdge(
                    number,
                    label,
                    tuple(int(t) for t in targets.children),
                    state_marks | self.marks(sig),
                    self.at(node),
                )
            )
        return out
