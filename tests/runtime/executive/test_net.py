"""The procedural net: the APPENDIX example, anytime plans, backward and forward planning."""

from __future__ import annotations

import pytest

from runtime.executive import ProceduralNet, parse_plans
from runtime.executive.net import NetError
from runtime.executive.planner import Planner
from runtime.executive.synthetic import ternary_plans
from runtime.world import WorldModel
from tests.runtime.executive.fake_robot import small_world

APPENDIX = """
plans:
  N1: {subplans: [N2(), N3(), N4()]}
  N2: {subplans: [N5(), N6()]}
  N3: {}
  N4: {subplans: [N7(), N8()]}
  N5: {}
  N6: {}
  N7: {}
  N8: {}
"""


def grow(text: str, action: str = "N1") -> tuple[ProceduralNet, list[str]]:
    """Expand a net fully; return it and the time chain after every cycle."""
    planner = Planner(parse_plans(text), None)
    net = planner.command(action, {})
    chains = [net.chain_text()]
    while not net.complete:
        planner.expand_one(net, None)
        chains.append(net.chain_text())
    return net, chains


def test_appendix_net_and_time_chains():
    net, chains = grow(APPENDIX)
    assert [[n.id for n in level] for level in net.levels()] == [[1], [2, 3, 4], [5, 6, 7, 8]]
    assert [n.name for n in net.root.subtree()] == [f"N{k}" for k in range(1, 9)]
    # after expanding node 1, then node 2 (the appendix's starting point and its step 9)
    assert chains[1] == "START -> 2 N2 -> 3 N3 -> 4 N4 -> END"
    assert chains[2] == "START -> 5 N5 -> 6 N6 -> 3 N3 -> 4 N4 -> END"
    assert chains[-1] == "START -> 5 N5 -> 6 N6 -> 3 N3 -> 7 N7 -> 8 N8 -> END"
    # anytime: after every cycle the chain runs from START to END (a complete plan)
    assert all(c.startswith("START -> ") and c.endswith(" -> END") for c in chains)
    # node 3 has no sons and stays in the chain; expanded fathers leave it
    assert net.root.sons[1].in_chain and not net.root.sons[0].in_chain


def test_appendix_link_operations_in_the_appendix_order():
    net, _ = grow(APPENDIX)
    log = net.log
    node2 = log[log.index(("pop", "1 N1")) + 1 : log.index(("pop", "2 N2")) + 1]
    assert node2 == [
        ("create", "5 N5"),  # step 2
        ("link", "START", "5 N5"),  # step 3: first son to the predecessor of the top
        ("place", "5 N5"),  # step 4
        ("create", "6 N6"),  # step 5
        ("link", "5 N5", "6 N6"),  # step 6: to the node at the bottom of the stack
        ("place", "6 N6"),  # step 7
        ("link", "6 N6", "3 N3"),  # step 8: last son to the successor of the top
        ("pop", "2 N2"),  # step 9
    ]
    assert log[log.index(("pop", "2 N2")) + 1] == ("pop", "3 N3")  # steps 10-11
    node4 = log[log.index(("pop", "3 N3")) + 1 : log.index(("pop", "4 N4")) + 1]
    assert node4 == [
        ("create", "7 N7"),  # step 12
        ("link", "3 N3", "7 N7"),  # step 13
        ("place", "7 N7"),  # step 14
        ("create", "8 N8"),  # step 15
        ("link", "7 N7", "8 N8"),  # step 16
        ("place", "8 N8"),  # step 17
        ("link", "8 N8", "END"),  # step 18
        ("pop", "4 N4"),
    ]
    links = [entry[1:] for entry in log if entry[0] == "link"]
    assert links[4:] == [  # after node 1's four links
        ("START", "5 N5"), ("5 N5", "6 N6"), ("6 N6", "3 N3"),
        ("3 N3", "7 N7"), ("7 N7", "8 N8"), ("8 N8", "END"),
    ]  # fmt: skip


def test_brothers_and_first_last_flags():
    net, _ = grow(APPENDIX)
    two, three, four = net.root.sons
    assert (two.prev_brother, two.next_brother, three.next_brother, four.next_brother) == (
        None, three, four, None,
    )  # fmt: skip
    assert [(n.first_son, n.last_son) for n in net.root.sons] == [
        (True, False), (False, False), (False, True),
    ]  # fmt: skip
    assert all(s.father is four for s in four.sons)


BACKWARD = """
plans:
  TOP: {subplans: [P(), S()]}
  P: {subplans: [A(), B(), C()]}
  S:                                   # backward planning at S edits P's sons (Figure 12)
    edit:
      - delete: B
      - {insert: X(), after: C}
      - interchange: [A, C]
      - copy-features: [C, A]
    subplans: [T()]
  A: {features: {f: 1}}
  B: {}
  C: {features: {g: 2}}
  X: {}
  T: {}
"""


def test_backward_planning_deletes_inserts_interchanges_and_copies():
    net, chains = grow(BACKWARD, "TOP")
    assert chains[2] == "START -> 4 A -> 5 B -> 6 C -> 3 S -> END"  # P expanded
    # S expands: B deleted, X inserted after C (numbered 7, before S's son T), A and C
    # interchanged, C's features copied onto A
    assert chains[3] == "START -> 6 C -> 4 A -> 7 X -> 8 T -> END"
    p = net.root.sons[0]
    assert [n.name for n in p.sons] == ["C", "A", "X"]
    assert [(n.first_son, n.last_son) for n in p.sons] == [
        (True, False),
        (False, False),
        (False, True),
    ]
    a = next(n for n in p.sons if n.name == "A")
    assert a.features == {"f": 1.0, "g": 2.0}
    assert all(n.name != "B" for n in net.nodes())
    assert chains[-1] == chains[3]  # the rest have no sons


def test_deleting_the_command_node_or_an_ancestor_swap_is_refused():
    net = ProceduralNet("A")
    b, _ = net.expand_top(["B", "C"])
    (d,) = net.expand_top(["D"])
    with pytest.raises(NetError):
        net.delete(net.root)
    with pytest.raises(NetError):
        net.interchange(b, d)


FORWARD = """
plans:
  MOVE_OBJ:
    args: [OBJ]
    subplans:
      - PREPARE(OBJ)
      - defer: {if: HEAVY(OBJ), then: PUSH(OBJ), else: TRANSFER(OBJ)}
  PREPARE: {args: [OBJ]}
  PUSH: {args: [OBJ]}
  TRANSFER: {args: [OBJ], subplans: [PICKUP(OBJ)]}
  PICKUP: {args: [OBJ]}
"""


def test_forward_planning_names_the_son_only_when_it_is_expanded():
    for obj, decided, sons in (("Rock #12", "TRANSFER", ["PICKUP"]), ("heavy block", "PUSH", [])):
        planner = Planner(parse_plans(FORWARD), WorldModel(small_world()))
        net = planner.command("MOVE_OBJ", {"OBJ": obj})
        planner.expand_one(net, None)
        deferred = net.root.sons[1]
        assert deferred.name == "?" and deferred.spec.plan is None  # Figure 13
        assert net.chain_text() == "START -> 2 PREPARE -> 3 ? -> END"
        planner.expand_one(net, None)  # PREPARE
        planner.expand_one(net, None)  # the deferred son: decided now
        assert deferred.name == decided and [s.name for s in deferred.sons] == sons


def test_generated_nets_of_10_100_1000_nodes():
    for nodes in (10, 100, 1000):
        planner = Planner(parse_plans(ternary_plans(nodes)), WorldModel(small_world()))
        net = planner.command("P1", {"OBJ": "Rock #12"})
        while not net.complete:
            planner.expand_one(net, None)
        assert net.count == nodes and [n.id for n in net.nodes()] == list(range(1, nodes + 1))
        assert list(net.chain()) == list(leaves(net.root))  # the bottom, in time order


def leaves(node):
    """The nodes without sons under ``node``, depth first (the order of execution)."""
    if not node.sons:
        yield node
    for son in node.sons:
        yield from leaves(son)
