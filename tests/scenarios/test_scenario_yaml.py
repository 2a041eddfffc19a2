"""Scenario YAML: loading, writing, the shipped RQ5 files and every validation error."""

import textwrap

import pytest

from cc_drake.scenarios import (
    CausalModel,
    Scenario,
    causal_joint,
    get_scenario,
    load_scenario,
    read_scenario,
    scenario_from_yaml,
    scenario_names,
    scenario_to_yaml,
    validate_scenario,
    write_scenario,
)

VALID = textwrap.dedent(
    """\
    name: my/mass
    description: light against heavy cubes
    groups:
      - cells:
          - ranges: {mass: [0.01, 0.1]}
      - cells:
          - ranges: {mass: [0.4, 0.5], size: [0.05, 0.06]}
            weight: 2
          - ranges: {mass: [0.3, 0.4]}
    seed: 7
    objects:
      fit: [5, 6]
    """
)

CAUSAL = textwrap.dedent(
    """\
    name: my/causal
    causal_model:
      name: M1
      variables:
        - factor: gravity
          ranges: [[-4.5, -1.0], [-11.5, -8.0]]
        - factor: lateral_friction
          ranges: [[0.1, 0.28], [0.46, 0.64], [0.82, 1.0]]
          parent: gravity
          noise: [0, 1]
    groups:
      - when: {gravity: 1}
      - when: {gravity: 2}
    """
)


def test_valid_yaml_loads_with_defaults_kept():
    scenario = scenario_from_yaml(VALID)
    assert scenario.name == "my/mass"
    assert scenario.groups[1].cells[0].ranges == {"mass": [0.4, 0.5], "size": [0.05, 0.06]}
    assert scenario.groups[1].cells[0].weight == 2.0
    assert scenario.groups[1].cells[1].weight == 1.0
    assert scenario.seed == 7
    assert scenario.objects.fit == [5, 6]
    assert scenario.objects.eval == [10, 10] and scenario.objects.test == [10, 10]
    assert scenario.secondary is None and scenario.causal_model is None


@pytest.mark.parametrize(
    "name", ["rq1/gravity", "rq2/size/R/3", "rq3/mass/2", "rq4/size/mass", "rq5/C4"]
)
def test_yaml_round_trip_is_exact(name, tmp_path):
    scenario = get_scenario(name)
    assert scenario_from_yaml(scenario_to_yaml(scenario)) == scenario
    path = write_scenario(scenario, tmp_path / "scenario.yaml")
    assert read_scenario(path) == scenario


def test_load_scenario_takes_a_name_a_file_or_text(tmp_path):
    path = tmp_path / "mine.yaml"
    path.write_text(VALID)
    assert load_scenario("rq1/mass") == get_scenario("rq1/mass")
    assert load_scenario(path) == scenario_from_yaml(VALID)
    assert load_scenario(str(path)) == scenario_from_yaml(VALID)
    assert load_scenario(VALID).name == "my/mass"
    with pytest.raises(FileNotFoundError, match="missing.yaml"):
        load_scenario(str(tmp_path / "missing.yaml"))
    with pytest.raises(ValueError, match="unknown scenario name 'nonsense'"):
        load_scenario("nonsense")


def test_the_shipped_rq5_files_share_the_two_models():
    models = {name: get_scenario(name).causal_model for name in scenario_names("rq5")}
    assert {name: model.name for name, model in models.items()} == {
        "rq5/C1": "M1",
        "rq5/C2": "M1",
        "rq5/C3": "M2",
        "rq5/C4": "M2",
        "rq5/C5": "M2",
        "rq5/C6": "M2",
    }
    assert models["rq5/C1"] == models["rq5/C2"]
    assert models["rq5/C3"] == models["rq5/C4"] == models["rq5/C5"] == models["rq5/C6"]
    assert [(v.factor, v.parent, v.noise) for v in models["rq5/C3"].variables] == [
        ("gravity", "", []),
        ("lateral_friction", "gravity", [0, 1]),
        ("spinning_friction", "gravity", [0, 1]),
    ]


def test_causal_joint_of_m2_is_the_product_of_independent_noises():
    joint = causal_joint(get_scenario("rq5/C3").causal_model)
    assert len(joint) == 8
    assert sum(probability for _, probability in joint) == pytest.approx(1.0)
    for indices, probability in joint:
        assert probability == pytest.approx(1 / 8)
        assert indices["lateral_friction"] - indices["gravity"] in (0, 1)
        assert indices["spinning_friction"] - indices["gravity"] in (0, 1)


def test_rq5_groups_select_the_papers_squares():
    def squares(name):
        scenario = get_scenario(name)
        model = {v.factor: v.ranges for v in scenario.causal_model.variables}
        from cc_drake.scenarios import compiled_groups

        return [
            sorted(tuple(model[f].index(cell.ranges[f]) + 1 for f in model) for cell in cells)
            for cells in compiled_groups(scenario)
        ]

    # Index tuples follow the model's variable order: (G, L) or (G, L, S).
    assert squares("rq5/C1") == [[(1, 1), (1, 2)], [(2, 2), (2, 3)]]
    assert squares("rq5/C2") == [[(1, 1)], [(2, 3)]]
    assert squares("rq5/C4") == [[(1, 1, 1)], [(2, 3, 3)]]
    assert squares("rq5/C5") == [[(1, 1, 1)], [(1, 2, 1)]]
    assert squares("rq5/C6") == [[(1, 1, 1)], [(1, 1, 2)]]


def replace(text: str, old: str, new: str) -> str:
    assert old in text, old
    return text.replace(old, new)


BAD_YAML = {
    "unknown factor": (
        replace(VALID, "{mass: [0.01, 0.1]}", "{colour: [0.01, 0.1]}"),
        r"groups\[0\]\.cells\[0\]\.ranges = 'colour': unknown factor",
    ),
    "outside the full range": (
        replace(VALID, "[0.4, 0.5]", "[0.4, 0.6]"),
        r"groups\[1\]\.cells\[0\]\.ranges\['mass'\] = \[0\.4, 0\.6\]: outside the full range",
    ),
    "gravity written high first": (
        replace(CAUSAL, "[[-4.5, -1.0], [-11.5, -8.0]]", "[[-1.0, -4.5], [-11.5, -8.0]]"),
        r"causal_model\.variables\[0\]\.ranges\[0\] = \[-1\.0, -4\.5\]: low > high",
    ),
    "low > high": (
        replace(VALID, "[0.01, 0.1]", "[0.1, 0.01]"),
        r"ranges\['mass'\] = \[0\.1, 0\.01\]: low > high",
    ),
    "not a pair": (
        replace(VALID, "[0.01, 0.1]", "[0.01]"),
        r"ranges\['mass'\] = \[0\.01\]: a range must be a list \[low, high\]",
    ),
    "groups overlap": (
        replace(VALID, "[0.3, 0.4]", "[0.05, 0.2]"),
        r"groups = .*the groups overlap",
    ),
    "touching groups overlap": (
        replace(VALID, "[0.3, 0.4]", "[0.1, 0.2]"),
        r"the groups overlap",
    ),
    "empty group": (
        replace(VALID, "  - cells:\n      - ranges: {mass: [0.01, 0.1]}\n", "  - cells: []\n"),
        r"groups\[0\] = '<no cells, no when>': empty group",
    ),
    "empty cell": (
        replace(VALID, "{mass: [0.01, 0.1]}", "{}"),
        r"groups\[0\]\.cells\[0\]\.ranges = \{\}: empty cell",
    ),
    "one group": (
        VALID.split("  - cells:\n      - ranges: {mass: [0.4")[0] + "seed: 1\n",
        r"groups = '<1 groups>': a scenario has exactly 2 groups",
    ),
    "negative seed": (replace(VALID, "seed: 7", "seed: -1"), r"seed = -1: must be an integer >= 0"),
    "float seed": (replace(VALID, "seed: 7", "seed: 1.5"), r"'seed'.*1\.5"),
    "text seed": (replace(VALID, "seed: 7", "seed: seven"), r"seven.*line 10: 'seed: seven'"),
    "zero count": (
        replace(VALID, "fit: [5, 6]", "fit: [0, 6]"),
        r"objects\.fit\[0\] = 0: must be an integer >= 1",
    ),
    "three counts": (
        replace(VALID, "fit: [5, 6]", "eval: [5, 6, 7]"),
        r"objects\.eval = \[5, 6, 7\]: must be \[n0, n1\]",
    ),
    "zero weight": (
        replace(VALID, "weight: 2", "weight: 0"),
        r"cells\[0\]\.weight = 0\.0: must be finite and > 0",
    ),
    "empty name": (
        replace(VALID, "name: my/mass", "name: ''"),
        r"name = '': must be a non-empty string",
    ),
    "typo in a field": (replace(VALID, "seed: 7", "sead: 7"), r"sead"),
    "broken yaml": (VALID + "groups: [\n", r"scenario <yaml text>:"),
    "secondary named by the groups": (
        VALID + "secondary: {factor: size, ranges: [[0.05, 0.06], [0.08, 0.1]]}\n",
        r"secondary\.factor = 'size': already set by the groups",
    ),
    "secondary outside its range": (
        VALID + "secondary: {factor: gravity, ranges: [[-12.0, -8.0]]}\n",
        r"secondary\.ranges\[0\] = \[-12\.0, -8\.0\]: outside the full range",
    ),
    "unknown parent": (
        replace(CAUSAL, "parent: gravity", "parent: mass"),
        r"causal_model\.variables\[1\]\.parent = 'mass': must be an earlier variable",
    ),
    "child index out of range": (
        replace(CAUSAL, "noise: [0, 1]", "noise: [0, 2]"),
        r"index 4 = index\(gravity\) \+ N is outside 1\.\.3",
    ),
    "child without noise": (
        replace(CAUSAL, "      noise: [0, 1]\n", ""),
        r"variables\[1\]\.noise = \[\]: a child needs noise values",
    ),
    "overlapping ranges of a variable": (
        replace(CAUSAL, "[0.46, 0.64]", "[0.2, 0.64]"),
        r"variables\[1\]\.ranges = .*ranges 0 and 1 overlap",
    ),
    "when with an unknown variable": (
        replace(CAUSAL, "{gravity: 2}", "{mass: 2}"),
        r"groups\[1\]\.when = 'mass': not a variable of the causal model 'M1'",
    ),
    "when index too large": (
        replace(CAUSAL, "{gravity: 2}", "{gravity: 3}"),
        r"groups\[1\]\.when\['gravity'\] = 3: gravity has 2 ranges",
    ),
    "when matching nothing": (
        replace(CAUSAL, "{gravity: 2}", "{gravity: 1, lateral_friction: 3}"),
        r"groups\[1\]\.when = .*empty group: no object of the model matches",
    ),
    "when groups overlap": (
        replace(CAUSAL, "{gravity: 2}", "{lateral_friction: 2}"),
        r"the groups overlap",
    ),
    "when without a model": (
        CAUSAL.split("groups:")[0].split("causal_model:")[0]
        + "groups:"
        + CAUSAL.split("groups:")[1],
        r"groups\[0\]\.when = \{'gravity': 1\}: when needs a causal_model",
    ),
}


@pytest.mark.parametrize("case", sorted(BAD_YAML))
def test_every_validation_error_names_the_field_and_value(case):
    text, message = BAD_YAML[case]
    with pytest.raises(ValueError, match=message):
        scenario_from_yaml(text)


def test_the_bad_cases_differ_from_valid_files_only_by_the_mistake():
    assert scenario_from_yaml(VALID).name == "my/mass"
    assert scenario_from_yaml(CAUSAL).causal_model.name == "M1"


def test_validation_also_checks_scenarios_built_in_code():
    scenario = get_scenario("rq1/mass")
    scenario.seed = True
    with pytest.raises(ValueError, match="seed = True: must be an integer >= 0"):
        validate_scenario(scenario)
    with pytest.raises(ValueError, match="a scenario has exactly 2 groups"):
        validate_scenario(Scenario(name="empty"))
    with pytest.raises(ValueError, match="a causal model needs variables"):
        validate_scenario(Scenario(name="x", causal_model=CausalModel(name="M0")))
