"""POMDPX features on small files: the valve2 example of formats.md section 2 and friends."""

import re
import warnings

import numpy as np
import pytest

from compiler.errors import PomdpcWarning
from compiler.formats.pomdpx.file import read
from compiler.ir.check import unrevealed_observed

VALVE2 = """<?xml version="1.0" encoding="UTF-8"?>
<pomdpx version="1.0" id="valve2">
 <Discount>0.95</Discount>
 <Variable>
  <StateVar vnamePrev="power_0" vnameCurr="power_1" fullyObs="true"><ValueEnum>off on</ValueEnum></StateVar>
  <StateVar vnamePrev="valve_0" vnameCurr="valve_1"><ValueEnum>ok leaking</ValueEnum></StateVar>
  <ObsVar vname="sensor"><ValueEnum>dry wet</ValueEnum></ObsVar>
  <ActionVar vname="act"><ValueEnum>inspect repair toggle</ValueEnum></ActionVar>
  <RewardVar vname="r_leak"/><RewardVar vname="r_act"/>
 </Variable>
 <InitialStateBelief>
  <CondProb><Var>power_0</Var><Parent>null</Parent><Parameter type="TBL">
   <Entry><Instance>-</Instance><ProbTable>0 1</ProbTable></Entry></Parameter></CondProb>
  <CondProb><Var>valve_0</Var><Parent>null</Parent><Parameter type="TBL">
   <Entry><Instance>-</Instance><ProbTable>0.8 0.2</ProbTable></Entry></Parameter></CondProb>
 </InitialStateBelief>
 <StateTransitionFunction>
  <CondProb><Var>power_1</Var><Parent>act power_0</Parent><Parameter type="TBL">
   <Entry><Instance>* - -</Instance><ProbTable>identity</ProbTable></Entry>
   <Entry><Instance>toggle - -</Instance><ProbTable>0 1 1 0</ProbTable></Entry></Parameter></CondProb>
  <CondProb><Var>valve_1</Var><Parent>act power_0 valve_0</Parent><Parameter type="TBL">
   <Entry><Instance>* * - -</Instance><ProbTable>0.9 0.1 0 1</ProbTable></Entry>
   <Entry><Instance>repair off * -</Instance><ProbTable>1 0</ProbTable></Entry></Parameter></CondProb>
 </StateTransitionFunction>
 <ObsFunction>
  <CondProb><Var>sensor</Var><Parent>act valve_1</Parent><Parameter type="TBL">
   <Entry><Instance>* * -</Instance><ProbTable>0.5 0.5</ProbTable></Entry>
   <Entry><Instance>inspect - -</Instance><ProbTable>0.9 0.1 0.2 0.8</ProbTable></Entry></Parameter></CondProb>
 </ObsFunction>
 <RewardFunction>
  <Func><Var>r_leak</Var><Parent>valve_0</Parent><Parameter type="TBL">
   <Entry><Instance>leaking</Instance><ValueTable>-10</ValueTable></Entry></Parameter></Func>
  <Func><Var>r_act</Var><Parent>act</Parent><Parameter type="TBL">
   <Entry><Instance>-</Instance><ValueTable>-1 -5 0</ValueTable></Entry></Parameter></Func>
 </RewardFunction>
</pomdpx>
"""  # noqa: E501 (formats.md's example, verbatim)


def load(tmp_path, text, *, expect_warning=False):
    path = tmp_path / "m.pomdpx"
    path.write_text(text, encoding="utf-8")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        model = read(path)
    located = [str(w.message) for w in caught if issubclass(w.category, PomdpcWarning)]
    assert bool(located) == expect_warning, located
    return model


def test_valve2_spaces_and_observed_marks(tmp_path):
    m = load(tmp_path, VALVE2)
    assert [v.name for v in m.states.variables] == ["power", "valve"]
    assert m.observed_variables == ["power"]
    assert m.states.names() == ["off|ok", "off|leaking", "on|ok", "on|leaking"]
    assert m.actions.names() == ["inspect", "repair", "toggle"]
    # the sensor does not reveal the fullyObs power: it is folded into the observations
    assert [v.name for v in m.observations.variables] == ["sensor", "power"]
    assert m.observations.names() == ["dry|off", "dry|on", "wet|off", "wet|on"]
    assert m.metadata["folded_into_observations"] == ["power"]
    assert unrevealed_observed(m) is None
    assert m.discount == 0.95


def test_valve2_entries(tmp_path):
    m = load(tmp_path, VALVE2)
    S, A, Z = m.states.index, m.actions.index, m.observations.index
    assert m.b0.tolist() == [0.0, 0.0, 0.8, 0.2]
    # the later 'repair off * -' Entry overwrites '* * - -' for power off only
    assert m.T[A("repair")][S("off|leaking"), S("off|ok")] == 1.0
    assert m.T[A("repair")][S("on|leaking"), S("on|leaking")] == 1.0
    assert m.T[A("toggle")][S("off|ok"), S("on|ok")] == pytest.approx(0.9)
    assert m.T[A("toggle")][S("off|ok"), S("on|leaking")] == pytest.approx(0.1)
    assert m.T[A("inspect")][S("on|ok")].toarray().tolist() == [[0.0, 0.0, 0.9, 0.1]]
    assert m.O[A("inspect")][S("on|leaking"), Z("dry|on")] == 0.2
    assert m.O[A("repair")][S("off|ok")].toarray().tolist() == [[0.5, 0.0, 0.5, 0.0]]
    # separate Funcs add up
    assert m.R[S("off|leaking"), A("repair")] == -15.0
    assert m.R[S("on|ok"), A("inspect")] == -1.0
    assert m.R[S("on|ok"), A("toggle")] == 0.0


def flat_file(body, *, states="<ValueEnum>a b</ValueEnum>", obs="<NumValues>2</NumValues>"):
    return f"""<?xml version="1.0"?><pomdpx version="1.0"><Discount>0.9</Discount><Variable>
<StateVar vnamePrev="x_0" vnameCurr="x_1">{states}</StateVar>
<ObsVar vname="z">{obs}</ObsVar>
<ActionVar vname="act"><ValueEnum>go stay</ValueEnum></ActionVar>
<RewardVar vname="r"/></Variable>{body}</pomdpx>"""


B0 = """<InitialStateBelief><CondProb><Var>x_0</Var><Parent>null</Parent><Parameter>
<Entry><Instance>-</Instance><ProbTable>uniform</ProbTable></Entry></Parameter></CondProb>
</InitialStateBelief>"""
T_IDENTITY = """<StateTransitionFunction><CondProb><Var>x_1</Var><Parent>act x_0</Parent>
<Parameter><Entry><Instance>* - -</Instance><ProbTable>identity</ProbTable></Entry>
</Parameter></CondProb></StateTransitionFunction>"""
O_HALF = """<ObsFunction><CondProb><Var>z</Var><Parent>x_1</Parent><Parameter>
<Entry><Instance>* *</Instance><ProbTable>0.5</ProbTable></Entry></Parameter></CondProb>
</ObsFunction>"""


def reward(parents, *entries):
    rows = "".join(
        f"<Entry><Instance>{i}</Instance><ValueTable>{v}</ValueTable></Entry>" for i, v in entries
    )
    return f"""<RewardFunction><Func><Var>r</Var><Parent>{parents}</Parent><Parameter>{rows}
</Parameter></Func></RewardFunction>"""


def test_numvalues_star_single_number_and_uniform(tmp_path):
    m = load(tmp_path, flat_file(B0 + T_IDENTITY + O_HALF + reward("act", ("*", 1))))
    assert m.observations.names() == ["o0", "o1"]
    assert m.b0.tolist() == [0.5, 0.5]
    assert m.O[0].toarray().tolist() == [[0.5, 0.5], [0.5, 0.5]]
    assert m.T[1].toarray().tolist() == [[1.0, 0.0], [0.0, 1.0]]
    assert m.R.tolist() == [[1.0, 1.0], [1.0, 1.0]]


def test_later_entries_overwrite_within_a_func(tmp_path):
    r = reward("act x_0", ("* *", 3), ("go b", 0), ("- a", "7 8"))
    m = load(tmp_path, flat_file(B0 + T_IDENTITY + O_HALF + r))
    assert m.R.tolist() == [[7.0, 8.0], [0.0, 3.0]]


def test_reward_on_the_next_state_is_taken_in_expectation(tmp_path):
    t = """<StateTransitionFunction><CondProb><Var>x_1</Var><Parent>x_0</Parent><Parameter>
<Entry><Instance>- -</Instance><ProbTable>0.25 0.75 0 1</ProbTable></Entry></Parameter>
</CondProb></StateTransitionFunction>"""
    m = load(tmp_path, flat_file(B0 + t + O_HALF + reward("x_1", ("b", 4))))
    assert m.R.tolist() == [[3.0, 3.0], [4.0, 4.0]]


def test_transition_may_depend_on_another_next_state_variable(tmp_path):
    valve_given_next_power = """<CondProb><Var>valve_1</Var><Parent>power_1 valve_0</Parent>
<Parameter><Entry><Instance>* - -</Instance><ProbTable>identity</ProbTable></Entry>
<Entry><Instance>on - -</Instance><ProbTable>0.5 0.5 0.5 0.5</ProbTable></Entry>
</Parameter></CondProb>"""
    text = re.sub(
        r"<CondProb><Var>valve_1</Var>.*?</CondProb>", valve_given_next_power, VALVE2, flags=re.S
    )
    m = load(tmp_path, text)
    S, A = m.states.index, m.actions.index
    # toggle turns the power on, and with the power on the valve is a coin flip
    assert m.T[A("toggle")][S("off|ok")].toarray().tolist() == [[0.0, 0.0, 0.5, 0.5]]
    assert m.T[A("inspect")][S("off|leaking")].toarray().tolist() == [[0.0, 1.0, 0.0, 0.0]]


@pytest.mark.parametrize(
    ("body", "fragment"),
    [
        (
            B0 + T_IDENTITY.replace("* - -", "go - -") + O_HALF + reward("act", ("*", 0)),
            "no distribution of 'x_1' given act=stay, x_0=a",
        ),
        (
            B0
            + T_IDENTITY
            + O_HALF.replace(
                "<Instance>* *</Instance><ProbTable>0.5",
                "<Instance>* -</Instance><ProbTable>uniform",
            )
            + reward("act", ("*", 0)),
            "'uniform' only in <InitialStateBelief>",
        ),
    ],
    # "bad-sum" moved to test_distributions.py: issue 11 makes it an error
    ids=["missing-row", "uniform-outside-b0"],
)
def test_what_sarsop_only_warns_about_loads_with_a_located_warning(tmp_path, body, fragment):
    m = load(tmp_path, flat_file(body), expect_warning=True)
    assert any(fragment in w for w in m.metadata["warnings"]), m.metadata["warnings"]
    assert all(w.startswith(f"{tmp_path / 'm.pomdpx'}:") for w in m.metadata["warnings"])


def test_values_may_be_given_by_index(tmp_path):
    r = reward("act x_0", ("1 1", 2))
    m = load(tmp_path, flat_file(B0 + T_IDENTITY + O_HALF + r))
    assert m.R[1, 1] == 2.0 and np.count_nonzero(m.R) == 1
