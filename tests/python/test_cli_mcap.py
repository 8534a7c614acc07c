"""Reads the MCAP logs of `pvc-cli simulate` back with an independent implementation, the
`mcap` PyPI package (JSON decoded by hand), and checks topics, schemas, message counts,
time order and values against the run's own JSON summary.

The CLI binary is taken from $PVC_CLI (scripts/test-all builds it and exports the path),
else from target/debug/pvc-cli (or $CARGO_TARGET_DIR/debug/pvc-cli).
"""
from __future__ import annotations

import json
import math
import os
import subprocess
from pathlib import Path

import pytest
from mcap.reader import make_reader

REPO = Path(__file__).resolve().parents[2]
H = 0.004  # the examples' sample time (s)


def _cli() -> Path:
    candidates = [os.environ.get("PVC_CLI")]
    target = os.environ.get("CARGO_TARGET_DIR")
    if target:
        candidates.append(str(Path(target) / "debug" / "pvc-cli"))
    candidates.append(str(REPO / "target" / "debug" / "pvc-cli"))
    for c in candidates:
        if c and Path(c).is_file():
            return Path(c)
    pytest.skip("pvc-cli not built: run `cargo build -p pvc-cli` or set PVC_CLI")


def _simulate(tmp_path: Path, example: str, *extra: str, expect: int = 0):
    mcap_path = tmp_path / "run.mcap"
    summary_path = tmp_path / "summary.json"
    cmd = [str(_cli()), "simulate", str(REPO / "examples" / example), "--mcap", str(mcap_path),
           "-o", str(summary_path), "--quiet", *extra]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert done.returncode == expect, done.stderr
    return mcap_path, json.loads(summary_path.read_text())


def _read(path: Path):
    """Summary, metadata and every message in file order, JSON-decoded by hand."""
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        metadata = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
        messages = []
        for schema, channel, message in reader.iter_messages(log_time_order=False):
            messages.append((schema, channel, message, json.loads(message.data.decode("utf-8"))))
    return summary, metadata, messages


def _by_topic(messages):
    out: dict[str, list] = {}
    for schema, channel, message, data in messages:
        out.setdefault(channel.topic, []).append((schema, channel, message, data))
    return out


EXPECTED_SCHEMAS = {
    "/pvc/state": "pvc.PvcState",
    "/joints": "pvc.Joints",
    "/profile/nominal": "pvc.NominalPoint",
    "/log": "foxglove.Log",
    "/tcp_error": "pvc.TcpError",
}


def test_thesis_2axis_log_matches_its_summary(tmp_path):
    path, summary = _simulate(tmp_path, "01_thesis_2axis.toml", "--intervals", "60")
    stats, metadata, messages = _read(path)
    topics = _by_topic(messages)

    # topics and schemas: JSON schema channels, JSON messages, fields as the schema says
    assert set(topics) == {"/pvc/state", "/joints", "/profile/nominal", "/log"}
    for topic, items in topics.items():
        schema, channel = items[0][0], items[0][1]
        assert schema.encoding == "jsonschema" and channel.message_encoding == "json"
        assert schema.name == EXPECTED_SCHEMAS[topic]
        doc = json.loads(schema.data)
        props, required = doc["properties"], set(doc.get("required", []))
        for *_, data in items:
            assert set(data) <= set(props), (topic, set(data) - set(props))
            assert required <= set(data), (topic, required - set(data))

    # counts: the file's statistics, the messages read, and the run's own figures agree
    counts = {t: len(v) for t, v in topics.items()}
    by_id = {stats.channels[cid].topic: n for cid, n in stats.statistics.channel_message_counts.items()}
    assert by_id == counts
    assert counts["/pvc/state"] == counts["/joints"] == summary["steps"]
    assert counts["/profile/nominal"] == 61  # N + 1 grid points

    # time order: non-decreasing log times over the whole file, equal to each message's t
    times = [m.log_time for _, _, m, _ in messages]
    assert times == sorted(times)
    for _, channel, message, data in messages:
        if channel.topic != "/log":
            assert message.log_time == round(data["t"] * 1e9)

    # values against the summary
    states = [d for *_, d in topics["/pvc/state"]]
    joints = [d for *_, d in topics["/joints"]]
    max_err = max(abs(e) for j in joints for e in j["error"])
    assert max_err == pytest.approx(summary["max_joint_error"], rel=1e-12, abs=1e-15)
    t_end = summary["traversal_time"]
    moving = [s for s in states if s["t"] < t_end - 0.5 * H]
    share = sum(s["limits_active"] for s in moving) / len(moving)
    assert share == pytest.approx(summary["limits_active_share"], abs=1e-12)
    assert states[-1]["sigma"] == pytest.approx(summary["final_sigma"], abs=1e-3)
    assert all(s["sigma_dot"] >= 0 and 0 <= s["gamma"] <= 1 for s in states)
    sigmas = [s["sigma"] for s in states]
    assert sigmas == sorted(sigmas), "σ never decreases"
    assert summary["reached_end"] is True

    # the nominal profile ends at rest at the optimal traversal time (the logged profile)
    nominal = [d for *_, d in topics["/profile/nominal"]]
    assert nominal[0]["v1"] == 0.0 and nominal[-1]["v1"] == 0.0
    assert nominal[-1]["t"] == pytest.approx(summary["nominal_traversal_time"], rel=1e-9)

    # events and metadata
    logs = [d for *_, d in topics["/log"]]
    assert logs[0]["message"].startswith("started") and logs[-1]["message"].startswith("reached the end")
    assert all(d["level"] in (1, 2, 3, 4, 5) and d["name"] == "pvc" for d in logs)
    assert metadata["pvc"]["problem"] == (REPO / "examples" / "01_thesis_2axis.toml").read_text()
    assert metadata["pvc"]["unit:/pvc/state.sigma_dot"] == "1/s"
    assert float(metadata["summary"]["traversal_time"]) == pytest.approx(t_end)


def test_irb140_tcp_error_matches_its_summary(tmp_path):
    path, summary = _simulate(tmp_path, "02_irb140.toml", "--intervals", "40", "--model-error", "1=0.8")
    _, _, messages = _read(path)
    topics = _by_topic(messages)
    assert set(topics) == set(EXPECTED_SCHEMAS)
    tcp = [d for *_, d in topics["/tcp_error"]]
    assert len(tcp) == summary["steps"]
    for d in tcp:
        assert d["norm"] == pytest.approx(math.sqrt(d["x"] ** 2 + d["y"] ** 2 + d["z"] ** 2), rel=1e-12)
    moving = [d for d in tcp if d["t"] < summary["traversal_time"] - 0.5 * H]
    assert max(d["norm"] for d in moving) == pytest.approx(summary["max_tcp_error"], rel=1e-9)
    joints = [d for *_, d in topics["/joints"]]
    assert all(len(j["q"]) == 6 and len(j["input_max"]) == 6 for j in joints)


def test_a_failed_run_leaves_a_readable_log_with_the_error_last(tmp_path):
    path, summary = _simulate(tmp_path, "01_thesis_2axis.toml", "--intervals", "40", "--t-max", "0.5", expect=4)
    stats, metadata, messages = _read(path)
    logs = [d for _, ch, _, d in messages if ch.topic == "/log"]
    assert logs[-1]["level"] == 4 and "did not reach the end" in logs[-1]["message"]
    assert metadata["summary"]["reached_end"] == "false"
    assert summary["reached_end"] is False
    error_time = [m.log_time for _, ch, m, d in messages if ch.topic == "/log" and d["level"] == 4]
    assert error_time == [round(0.5e9)]
    assert summary["traversal_time"] == pytest.approx(0.5)
