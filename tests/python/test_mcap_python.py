"""An MCAP log written from Python (Run.write_mcap, through pvc_log) read back with the
independent `mcap` package: topics, schemas, encodings, counts, time order and values."""
import json
import pathlib

import numpy as np
import pytest
from mcap.reader import make_reader

import pvc


@pytest.fixture(scope="module")
def run_and_result():
    csv = pathlib.Path(__file__).resolve().parents[2] / "examples" / "irb140_path.csv"
    path, _ = pvc.Spline.fit_recording(np.loadtxt(csv, delimiter=",", skiprows=1), 1e-3)
    result = pvc.solve(path, pvc.JointModels.irb140(), intervals=200)
    return pvc.simulate(result, alpha=500.0, k=50.0), result


@pytest.fixture(scope="module")
def log(run_and_result, tmp_path_factory):
    run, _ = run_and_result
    file = tmp_path_factory.mktemp("mcap") / "run.mcap"
    written = run.write_mcap(file, command="pytest")
    assert pathlib.Path(written) == file
    with open(file, "rb") as f:
        reader = make_reader(f)
        messages = [(ch.topic, sc, msg.log_time, json.loads(msg.data)) for sc, ch, msg in reader.iter_messages(log_time_order=False)]
        metadata = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
    return messages, metadata


def by_topic(messages, topic):
    return [m for t, _, _, m in messages if t == topic]


def test_topics_schemas_and_encodings(log):
    messages, _ = log
    topics = {t for t, _, _, _ in messages}
    assert {"/pvc/state", "/joints", "/tcp_error", "/profile/nominal", "/log"} <= topics
    for topic, schema, _, _ in messages:
        assert schema.encoding == "jsonschema", topic
        json.loads(schema.data)  # a valid JSON schema document


def test_counts_and_time_order_match_the_run(log, run_and_result):
    messages, _ = log
    run, result = run_and_result
    assert len(by_topic(messages, "/pvc/state")) == len(run)
    assert len(by_topic(messages, "/joints")) == len(run)
    assert len(by_topic(messages, "/tcp_error")) == len(run)
    assert len(by_topic(messages, "/profile/nominal")) == result.intervals + 1
    times = [t for _, _, t, _ in messages]
    assert times == sorted(times)  # written in log-time order


def test_values_match_the_run_arrays(log, run_and_result):
    messages, _ = log
    run, result = run_and_result
    state = by_topic(messages, "/pvc/state")
    np.testing.assert_array_equal([m["sigma"] for m in state], run.sigma)
    np.testing.assert_array_equal([m["gamma"] for m in state], run.gamma)
    assert [m["reason"] for m in state] == list(run.reason)
    joints = by_topic(messages, "/joints")
    np.testing.assert_array_equal([m["q"] for m in joints], run.q)
    np.testing.assert_array_equal([m["input"] for m in joints], run.tau)
    tcp = by_topic(messages, "/tcp_error")
    np.testing.assert_allclose([m["norm"] * 1e3 for m in tcp], np.linalg.norm(run.tcp_error_mm, axis=1), rtol=1e-12)
    nominal = by_topic(messages, "/profile/nominal")
    np.testing.assert_array_equal([m["v1"] for m in nominal], result.v1)
    events = [m["message"] for m in by_topic(messages, "/log")]
    assert events[0].startswith("started") and any(e.startswith("reached the end") for e in events)


def test_metadata_records_units_and_summary(log, run_and_result):
    _, metadata = log
    run, _ = run_and_result
    assert "pvc" in metadata and "summary" in metadata
    assert float(metadata["summary"]["traversal_time"]) == pytest.approx(run.T)


def test_unwritable_path_raises_and_leaves_no_file(run_and_result, tmp_path):
    run, _ = run_and_result
    target = tmp_path / "missing-dir" / "run.mcap"
    with pytest.raises(pvc.LogError) as info:
        run.write_mcap(target)
    assert "missing-dir" in str(info.value) or "No such file" in str(info.value), str(info.value)
    assert not target.exists() and not (tmp_path / "missing-dir").exists()
