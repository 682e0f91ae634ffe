"""Maps: load_map, default_map, generate_polytunnel and every Map member, against the CLI."""

import json
import math
import os
import re
import sys

import pytest

import mrpp
from support import CLOCKHOUSE, MAZE, RISEHOLME, cli, cli_error, write_ascii_map

SHIPPED = [CLOCKHOUSE, RISEHOLME, MAZE]

# A one-way loop a -> b -> c -> a with a dead end d that has no way back, and an island e.
ONE_WAY = """
a-->b
|   |
d   c
"""


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_info_is_what_map_info_json_prints(path):
    m = mrpp.load_map(path)
    assert m.info() == json.loads(cli("map", "info", path, "--json").stdout)
    assert m.source == os.fspath(path)


def test_default_map_is_the_cli_default_and_the_generator_default():
    m = mrpp.default_map()
    info = m.info()
    assert info == json.loads(cli("map", "info", "--json").stdout)
    assert (info["nodes"], info["directed_edges"]) == (414, 1056)
    assert m.source is None
    assert m.info() == mrpp.generate_polytunnel().info()
    assert [n for n in m.nodes] == mrpp.generate_polytunnel().nodes


def test_nodes_and_edges_are_the_file_s(tmp_path):
    path = write_ascii_map(tmp_path, "tiny", ONE_WAY)
    m = mrpp.load_map(path)
    assert m.name == "tiny"
    assert [(n.name, n.x, n.y) for n in m.nodes] == [
        ("a", 0.0, 0.0), ("b", 4.0, 0.0), ("d", 0.0, -4.0), ("c", 4.0, -4.0)]
    edges = {(e.from_, e.to): e for e in m.edges}
    assert set(edges) == {("a", "b"), ("a", "d"), ("d", "a"), ("b", "c"), ("c", "b")}
    assert edges["a", "b"].length == 4.0 and edges["a", "b"].max_speed == 1.0
    assert edges["a", "b"].envelope_width == math.inf
    assert edges["a", "b"].action == "move_base" and edges["a", "b"].restriction == "True"
    assert m.node("c") == mrpp.Node("c", 4.0, -4.0, ())
    with pytest.raises(mrpp.UnknownNameError, match="map 'tiny': no node named 'e'"):
        m.node("e")
    with pytest.raises(TypeError):
        m.node(1)
    assert repr(m) == "<mrpp.Map 'tiny': 4 nodes, 5 directed edges>"
    # The records are copies: changing the list leaves the map alone.
    m.nodes.clear()
    assert len(m.nodes) == 4


def test_nodes_and_edges_match_the_trace_header():
    m = mrpp.load_map(CLOCKHOUSE)
    _, events = mrpp.simulate(m, "naive", robots=2, duration=1, trace=True)
    header = events[0]["map"]
    assert [(n["name"], n["x"], n["y"]) for n in header["nodes"]] == [
        (n.name, n.x, n.y) for n in m.nodes]
    assert [(e["from"], e["to"], e["length"], e["max_speed"]) for e in header["edges"]] == [
        (e.from_, e.to, e.length, e.max_speed) for e in m.edges]
    tags = {n.name: n.tags for n in m.nodes}
    assert all(isinstance(t, tuple) for t in tags.values())
    assert any(tags.values()), "Clock House nodes carry tags"


def test_load_map_default_max_speed(tmp_path):
    text = json.dumps({"name": "two", "nodes": [
        {"node": {"name": "a", "pose": {"position": {"x": 0, "y": 0}},
                  "edges": [{"node": "b"}]}},
        {"node": {"name": "b", "pose": {"position": {"x": 3, "y": 4}},
                  "edges": [{"node": "a"}]}}]})
    (tmp_path / "two.tmap2").write_text(text)
    assert {e.max_speed for e in mrpp.load_map(tmp_path / "two.tmap2").edges} == {1.0}
    m = mrpp.load_map(str(tmp_path / "two.tmap2"), default_max_speed=0.25)
    assert {e.max_speed for e in m.edges} == {0.25}
    assert {e.length for e in m.edges} == {5.0}


@pytest.mark.parametrize("content,suffix", [
    (None, ".tmap2"),                                   # missing
    ("nodes: [\n", ".tmap2"),                           # not YAML
    ("name: x\nnodes:\n- node: {name: a}\n", ".tmap2"),  # no pose
    ("type octile\nheight 1\n", ".map"),                # bad grid
    ("whatever", ".txt"),                               # unknown format
])
def test_load_map_errors_are_the_cli_s(tmp_path, content, suffix):
    path = tmp_path / f"bad{suffix}"
    if content is not None:
        path.write_text(content)
    with pytest.raises(mrpp.MapError) as e:
        mrpp.load_map(path)
    assert str(e.value) == cli_error("map", "info", path)
    assert str(path) in str(e.value)


def test_load_map_bad_arguments():
    with pytest.raises(TypeError):
        mrpp.load_map(42)
    with pytest.raises(mrpp.ConfigError, match="default max speed must be a positive"):
        mrpp.load_map(CLOCKHOUSE, default_max_speed=-1.0)
    with pytest.raises(TypeError):
        mrpp.load_map(CLOCKHOUSE, default_max_speed="fast")


def test_map_is_not_built_directly():
    with pytest.raises(TypeError, match="load_map"):
        mrpp.Map(object())


def route_cli(*args):
    out = dict(line.split(None, 1) for line in cli("route", *args).stdout.splitlines())
    return out["route"].split(), float(out["length"].split()[0]), float(out["time"].split()[0])


@pytest.mark.parametrize("by,speed", [("distance", 0.8), ("time", 0.8), ("time", 0.3)])
def test_shortest_route_is_mrpp_route(by, speed):
    nodes, length, time = route_cli("t0-r0-c5", "t3-r5-c7", "--by", by, "--speed", speed)
    r = mrpp.default_map().shortest_route("t0-r0-c5", "t3-r5-c7", speed, by=by)
    assert r.nodes == nodes
    assert round(r.length, 2) == length and round(r.time, 2) == time


def test_shortest_route_without_speed_uses_the_edge_limits(tmp_path):
    m = mrpp.load_map(write_ascii_map(tmp_path, "line", "a---b---c"))
    r = m.shortest_route("a", "c")
    assert r == mrpp.Route(["a", "b", "c"], 8.0, 8.0)  # 8 m at the edges' 1 m/s
    assert m.shortest_route("a", "c", 0.5).time == 16.0
    assert m.shortest_route("b", "b") == mrpp.Route(["b"], 0.0, 0.0)


def test_shortest_route_no_route_and_bad_input(tmp_path):
    m = mrpp.load_map(write_ascii_map(tmp_path, "oneway", ONE_WAY))
    assert m.shortest_route("a", "c").nodes == ["a", "b", "c"]
    assert m.shortest_route("c", "a") is None  # b -> a is one way the other way
    with pytest.raises(mrpp.UnknownNameError) as e:
        mrpp.default_map().shortest_route("t0-r0-c0", "nope")
    assert str(e.value) == cli_error("route", "t0-r0-c0", "nope")
    for speed in (0.0, -1.0, math.inf, math.nan):
        with pytest.raises(mrpp.ConfigError, match="speed must be a positive number"):
            m.shortest_route("a", "c", speed)
    with pytest.raises(mrpp.ConfigError, match="by must be 'distance' or 'time'"):
        m.shortest_route("a", "c", by="hops")
    with pytest.raises(TypeError):
        m.shortest_route("a", 3)


def tmap2_body(path):
    """A written tmap2 without its time stamp."""
    return [l for l in path.read_text().splitlines() if "last_updated" not in l]


def test_write_tmap2_round_trips_and_matches_the_cli_generator(tmp_path):
    m = mrpp.generate_polytunnel(tunnels=2, rows_per_tunnel=3, row_ends="dead-end")
    m.write_tmap2(tmp_path / "py.tmap2")
    cli("map", "generate", "polytunnel", "--tunnels", 2, "--rows-per-tunnel", 3,
        "--row-ends", "dead-end", "-o", tmp_path / "cli.tmap2")

    assert tmap2_body(tmp_path / "py.tmap2") == tmap2_body(tmp_path / "cli.tmap2")
    back = mrpp.load_map(tmp_path / "py.tmap2")
    # The file lists edges by their from node, so the order (and the last bits of the summed
    # lengths) may change; the edges themselves may not.
    assert back.nodes == m.nodes and sorted(back.edges) == sorted(m.edges)
    info, back_info = m.info(), back.info()
    for k in ("directed_length_m", "undirected_length_m"):
        assert back_info.pop(k) == pytest.approx(info.pop(k), rel=1e-12)
    assert back_info == info


def test_write_tmap2_never_overwrites_its_input_or_leaves_partial_files(tmp_path):
    src = write_ascii_map(tmp_path, "mine", "a---b")
    before = src.read_bytes()
    m = mrpp.load_map(src)
    with pytest.raises(mrpp.ConfigError, match="would overwrite its input"):
        m.write_tmap2(src)
    link = tmp_path / "link.tmap2"
    link.symlink_to(src)
    with pytest.raises(mrpp.ConfigError, match="would overwrite its input"):
        m.write_tmap2(link)
    assert src.read_bytes() == before
    with pytest.raises(mrpp.MapError, match="cannot"):
        m.write_tmap2(tmp_path / "missing-folder" / "x.tmap2")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link.tmap2", "mine.tmap2"]


def test_to_numpy_columns_are_the_records():
    import numpy

    m = mrpp.load_map(RISEHOLME)
    a = m.to_numpy()
    nodes, edges = m.nodes, m.edges
    assert a["xy"].shape == (len(nodes), 2) and a["xy"].dtype == numpy.float64
    assert a["xy"].tolist() == [[n.x, n.y] for n in nodes]
    names = [n.name for n in nodes]
    assert a["edge_index"].tolist() == [[names.index(e.from_), names.index(e.to)] for e in edges]
    assert a["length"].tolist() == [e.length for e in edges]
    assert a["max_speed"].tolist() == [e.max_speed for e in edges]
    a["xy"][0, 0] = 1e9  # writable copies: the map is untouched
    assert m.to_numpy()["xy"][0, 0] == nodes[0].x


def test_to_numpy_without_numpy_says_so(monkeypatch):
    monkeypatch.setitem(sys.modules, "numpy", None)
    with pytest.raises(ImportError, match="needs numpy"):
        mrpp.default_map().to_numpy()
    # Nothing else needs it.
    assert mrpp.default_map().info()["nodes"] == 414


def cli_generator_flags():
    """`mrpp map generate polytunnel --help`: flag (with underscores) -> default text."""
    text = cli("map", "generate", "polytunnel", "--help").stdout
    flags = dict(re.findall(r"--([a-z-]+) [A-Z]+(?::\{[^}]*\})?=(\S+)", text))
    return {k.replace("-", "_"): v for k, v in flags.items()}


def test_generator_knobs_are_the_cli_flags_with_their_defaults():
    flags = cli_generator_flags()
    import inspect

    params = inspect.signature(mrpp.generate_polytunnel).parameters
    assert list(params) == list(flags)
    for name, p in params.items():
        assert p.kind is inspect.Parameter.KEYWORD_ONLY
        text = flags[name]
        if isinstance(p.default, bool):
            assert p.default == (text == "true"), name
        elif isinstance(p.default, (int, float)):
            assert p.default == float(text), name
        else:
            assert p.default == text, name
        assert name in mrpp.generate_polytunnel.__doc__


@pytest.mark.parametrize("params", [
    dict(tunnels=2, rows_per_tunnel=4, nodes_per_row=5, row_length=20.0),
    dict(row_ends="dead-end", headland_lanes=1, road_nodes=0, name="small"),
    dict(tunnels=3, headland_lanes=3, headland_diagonals=False, lane_spacing=1.5,
         headland_offset=1, road_length=10, row_speed=0.3, headland_speed=0.9,
         road_speed=1.5, row_spacing=2, tunnel_spacing=5),
])
def test_generate_polytunnel_is_the_cli_generator(tmp_path, params):
    args = []
    for k, v in params.items():
        args += [f"--{k.replace('_', '-')}", str(v).lower() if isinstance(v, bool) else v]
    cli("map", "generate", "polytunnel", *args, "-o", tmp_path / "cli.tmap2")
    m = mrpp.generate_polytunnel(**params)
    m.write_tmap2(tmp_path / "py.tmap2")
    assert tmap2_body(tmp_path / "py.tmap2") == tmap2_body(tmp_path / "cli.tmap2")
    assert m.name == params.get("name", "polytunnel_farm")


@pytest.mark.parametrize("flag,value", [
    ("tunnels", 0), ("nodes_per_row", 1), ("row_length", -3.0), ("row_speed", 0),
    ("lane_spacing", math.inf), ("tunnels", 10**7),
])
def test_generate_polytunnel_range_errors_are_the_cli_s(tmp_path, flag, value):
    with pytest.raises(mrpp.MapError) as e:
        mrpp.generate_polytunnel(**{flag: value})
    cli_value = "inf" if value == math.inf else value
    assert str(e.value) == cli_error("map", "generate", "polytunnel",
                                     f"--{flag.replace('_', '-')}", cli_value,
                                     "-o", tmp_path / "x.tmap2")
    assert not (tmp_path / "x.tmap2").exists()


def test_generate_polytunnel_bad_arguments():
    with pytest.raises(mrpp.MapError, match="tunnels must not be negative"):
        mrpp.generate_polytunnel(tunnels=-1)
    with pytest.raises(mrpp.MapError, match="row_ends must be 'open' or 'dead-end'"):
        mrpp.generate_polytunnel(row_ends="closed")
    with pytest.raises(TypeError, match="unexpected keyword argument 'tunnel'"):
        mrpp.generate_polytunnel(tunnel=3)
    with pytest.raises(TypeError, match="tunnels must be an int"):
        mrpp.generate_polytunnel(tunnels=2.5)
    with pytest.raises(TypeError, match="headland_diagonals must be True or False"):
        mrpp.generate_polytunnel(headland_diagonals=1)
    with pytest.raises(TypeError, match="row_length must be a number"):
        mrpp.generate_polytunnel(row_length="long")
    with pytest.raises(TypeError):
        mrpp.generate_polytunnel(name=5)
    with pytest.raises(TypeError):
        mrpp.generate_polytunnel(2)
