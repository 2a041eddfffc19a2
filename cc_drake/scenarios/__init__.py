"""Scenarios: which objects an experiment uses and the group of each (docs/design.md#scenarios).

A scenario is data (:class:`Scenario`, YAML through Drake's typed YAML), built
for the paper's families by name (:func:`get_scenario`, :func:`scenarios_for`)
or read from a file (:func:`load_scenario`), and turned into objects by
:func:`sample_object_sets`. Modules, each importing only those before it:
``model`` (the dataclasses), ``cells`` (groups as weighted boxes),
``validation``, ``io`` (YAML), ``families`` (the paper's RQ1–RQ5), ``lookup``
(a name, a file or YAML text), ``sampling``, and ``dag`` (a scenario's causal DAG with
pydot; not imported here, so importing the package does not import pydot):

>>> from cc_drake.scenarios import get_scenario, sample_object_sets
>>> scenario = get_scenario("rq1/mass")
>>> [cell.ranges["mass"] for group in scenario.groups for cell in group.cells]
[[0.01, 0.17333333333333334], [0.33666666666666667, 0.5]]
>>> sets = sample_object_sets(scenario, seed=0)
>>> len(sets.fit), sets.fit.labels.tolist().count(1)
(20, 10)

See ``docs/scenarios.md`` for the YAML format and the families.
"""

from cc_drake.scenarios.cells import causal_joint, compiled_groups, group_cells, varying_factors
from cc_drake.scenarios.families import (
    CHAINS,
    PAPER_ENDS,
    RESEARCH_QUESTIONS,
    RQ2_LEVELS,
    RQ3_LEVELS,
    RQ4_PAIRS,
    RQ5_CLUSTERINGS,
    causal_scenario,
    full_range_scenario,
    gap_intervals,
    gap_scenario,
    get_scenario,
    granularity_intervals,
    granularity_scenario,
    is_builtin_name,
    multiple_factor_scenario,
    scenario_names,
    scenarios_for,
    thirds,
)
from cc_drake.scenarios.io import (
    read_scenario,
    scenario_from_yaml,
    scenario_to_yaml,
    write_scenario,
)
from cc_drake.scenarios.lookup import load_scenario
from cc_drake.scenarios.model import (
    CausalModel,
    CausalVariable,
    Cell,
    Group,
    ObjectCounts,
    Scenario,
    Secondary,
)
from cc_drake.scenarios.sampling import (
    SET_NAMES,
    LabelledObjects,
    ObjectSets,
    draw_from_cells,
    draw_secondary,
    sample_object_sets,
)
from cc_drake.scenarios.validation import validate_scenario

__all__ = [
    "CHAINS",
    "PAPER_ENDS",
    "RESEARCH_QUESTIONS",
    "RQ2_LEVELS",
    "RQ3_LEVELS",
    "RQ4_PAIRS",
    "RQ5_CLUSTERINGS",
    "SET_NAMES",
    "CausalModel",
    "CausalVariable",
    "Cell",
    "Group",
    "LabelledObjects",
    "ObjectCounts",
    "ObjectSets",
    "Scenario",
    "Secondary",
    "causal_joint",
    "causal_scenario",
    "compiled_groups",
    "draw_from_cells",
    "draw_secondary",
    "full_range_scenario",
    "gap_intervals",
    "gap_scenario",
    "get_scenario",
    "granularity_intervals",
    "granularity_scenario",
    "group_cells",
    "is_builtin_name",
    "load_scenario",
    "multiple_factor_scenario",
    "read_scenario",
    "sample_object_sets",
    "scenario_from_yaml",
    "scenario_names",
    "scenario_to_yaml",
    "scenarios_for",
    "thirds",
    "validate_scenario",
    "varying_factors",
    "write_scenario",
]
