"""Reads the MCAP log of a URDF robot's closed-loop run back with an independent
implementation (the `mcap` PyPI package, JSON decoded by hand) and checks the 3D topics:
`/tf` as `foxglove.FrameTransforms` naming the URDF's links, with unit quaternions, one
message per 40 ms of simulated time; `/scene/tool_path` with the planned and the followed tool
path, which start at the same tool point and stay within a few mm of each other.

The log is written by the Rust example `simulate_urdf --mcap` (pvc-log's recorder and
pvc-spec's `Scene`, as `pvc-cli simulate --mcap` logs a URDF run), taken from $PVC_URDF_EXAMPLE,
else target/debug/examples/simulate_urdf (build it with
`cargo build -p pvc-spec --example simulate_urdf`).
"""
from __future__ import annotations

import json
import math
import os
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
from mcap.reader import make_reader

REPO = Path(__file__).resolve().parents[2]


def _example() -> Path:
    candidates = [os.environ.get("PVC_URDF_EXAMPLE"), str(REPO / "target" / "debug" / "examples" / "simulate_urdf")]
    for c in candidates:
        if c and Path(c).is_file():
            return Path(c)
    pytest.skip("simulate_urdf not built: cargo build -p pvc-spec --example simulate_urdf")


@pytest.fixture(scope="module")
def messages(tmp_path_factory):
    path = tmp_path_factory.mktemp("urdf") / "run.mcap"
    subprocess.run([str(_example()), "--mcap", str(path)], check=True, capture_output=True, timeout=600)
    out: dict[str, list] = {}
    with open(path, "rb") as f:
        reader = make_reader(f)
        for schema, channel, message in reader.iter_messages():
            out.setdefault(channel.topic, []).append((schema.name, message.log_time, json.loads(message.data)))
    return out


def test_tf_names_the_urdf_links_with_unit_quaternions_every_40_ms(messages):
    tf = messages["/tf"]
    assert {s for s, _, _ in tf} == {"foxglove.FrameTransforms"}
    links = {l.get("name") for l in ET.parse(REPO / "examples/robots/irb140.urdf").getroot().iter("link")}
    times = [t for _, t, _ in tf]
    assert times == sorted(times)
    assert {b - a for a, b in zip(times, times[1:])} == {40_000_000}  # ns
    for _, _, msg in tf:
        assert len(msg["transforms"]) == 7  # six joints and the tool frame
        for x in msg["transforms"]:
            assert x["parent_frame_id"] in links
            assert x["child_frame_id"] in links | {"pvc_tool"}
            q = x["rotation"]
            assert math.isclose(math.sqrt(q["x"] ** 2 + q["y"] ** 2 + q["z"] ** 2 + q["w"] ** 2), 1.0, abs_tol=1e-9)


def test_planned_and_followed_tool_paths_agree_within_millimetres(messages):
    paths = {}
    for schema, _, msg in messages["/scene/tool_path"]:
        assert schema == "foxglove.SceneUpdate"
        for e in msg["entities"]:
            assert e["frame_id"] == "base_link"
            paths[e["id"]] = [(p["x"], p["y"], p["z"]) for p in e["lines"][0]["points"]]
    planned, followed = paths["planned"], paths["followed"]
    assert len(planned) == 151  # the grid's nodes
    assert len(followed) > 30
    assert math.dist(planned[0], followed[0]) < 1e-9  # both start at rest at f(s0)
    # every followed point lies within 1 mm of the planned polyline's vertices' hull region:
    # nearest planned vertex (grid spacing is a few mm), so allow the spacing
    spacing = max(math.dist(a, b) for a, b in zip(planned, planned[1:]))
    for p in followed:
        assert min(math.dist(p, q) for q in planned) < spacing + 1e-3
