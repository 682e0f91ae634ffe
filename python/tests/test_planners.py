"""mrpp.planners() against `mrpp planners` and docs/experiments.md."""

import re

import mrpp
from support import SOURCE_DIR, cli


def cli_planners():
    """`mrpp planners` as {name: (description, [(param, default text, choices, text)])}."""
    out = {}
    for line in cli("planners").stdout.splitlines():
        if line.startswith("    --param "):
            m = re.fullmatch(r"    --param (\w+)=(\S+?)(?: \{([^}]*)\})?(?: \[[^\]]*\])*  (.*)", line)
            assert m, line
            name, default, choices, text = m.groups()
            out[current][1].append((name, default, tuple(choices.split("|")) if choices else (),
                                    text))
        else:
            current, description = line.split(None, 1)
            out[current] = (description.strip(), [])
    return out


def test_planners_are_the_registry_the_cli_lists():
    ref = cli_planners()
    got = mrpp.planners()
    assert [p.name for p in got] == list(ref)
    for p in got:
        description, params = ref[p.name]
        assert p.description == description
        assert [(q.name, q.choices, q.description) for q in p.params] == [
            (n, c, t) for n, _, c, t in params]
        for q, (_, default, _, _) in zip(p.params, params):
            assert q.type in ("int", "float", "bool", "choice")
            if q.type == "bool":
                assert q.default is (default == "true")
            elif q.type == "int":
                assert type(q.default) is int and q.default == int(default)
            elif q.type == "float":
                assert type(q.default) is float and q.default == float(default)
            else:
                assert q.default == default and q.default in q.choices


def test_labels_are_the_paper_s():
    text = (SOURCE_DIR / "docs/experiments.md").read_text()
    table = dict(re.findall(r"^\| `([a-z-]+)` \| ([^|]+?) \|$", text, re.M))
    assert len(table) == len(mrpp.planners())
    labels = {p.name: p.label for p in mrpp.planners()}
    for name, cell in table.items():
        # The baseline's and the Corridor Planner's cells explain themselves after the label.
        assert cell == labels[name] or cell.startswith(labels[name] + " ("), name


def test_every_planner_runs_with_its_defaults_spelt_out():
    # The typed defaults are valid parameter values: passing them back changes nothing.
    for p in mrpp.planners():
        given = {q.name: q.default for q in p.params}
        a = mrpp.simulate(None, p.name, robots=4, duration=120, seed=3, params=given)
        b = mrpp.simulate(None, p.name, robots=4, duration=120, seed=3)
        assert a["tasks_per_robot"] == b["tasks_per_robot"], p.name
        assert a["plan_calls"] == b["plan_calls"], p.name
