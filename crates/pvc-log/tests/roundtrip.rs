//! Round trips through the MCAP reader of the `mcap` crate: what is written is what is read.

use std::collections::BTreeMap;

use pvc_log::{
    inspect, inspect_bytes, Joints, Level, LogError, LogFile, McapLog, NominalPoint, PvcState, RunInfo, RunLog,
    TcpError,
};

fn run_info() -> RunInfo {
    RunInfo {
        command: "test".into(),
        problem_file: "p.toml".into(),
        problem_text: "x = 1".into(),
        joints: 2,
        input_unit: "rad/s".into(),
        extra: BTreeMap::new(),
    }
}

#[test]
fn messages_counts_and_time_span_read_back() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let mut log = RunLog::create(&path, &run_info()).unwrap();
    log.event(0.0, Level::Info, "started").unwrap();
    for k in 0..10 {
        let t = 0.004 * k as f64;
        log.state(&PvcState { t, sigma: 0.01 * k as f64, ..PvcState::default() }).unwrap();
        log.joints(&Joints { t, q: vec![1.0, 2.0], ..Joints::default() }).unwrap();
        log.tcp_error(&TcpError { t, ..TcpError::default() }).unwrap();
    }
    log.nominal(&NominalPoint { t: 0.5, s: 1.0, ..NominalPoint::default() }).unwrap();
    log.event(0.036, Level::Error, "stopped").unwrap();
    log.summary(BTreeMap::from([("traversal_time".to_string(), "0.036".to_string())])).unwrap();
    assert_eq!(log.finish().unwrap(), path);

    let info = inspect(&path).unwrap();
    assert_eq!(info.messages, 33); // 3 × 10 per period + 1 nominal + 2 events
    let counts: BTreeMap<_, _> = info.topics.iter().map(|t| (t.topic.as_str(), t.messages)).collect();
    assert_eq!(
        counts,
        BTreeMap::from([("/joints", 10), ("/log", 2), ("/profile/nominal", 1), ("/pvc/state", 10), ("/tcp_error", 10)])
    );
    for t in &info.topics {
        assert_eq!(t.schema_encoding, "jsonschema");
        assert_eq!(t.message_encoding, "json");
    }
    let (t0, t1) = info.time_span.unwrap();
    assert_eq!(t0, 0.0);
    assert!((t1 - 0.5).abs() < 1e-12);
    assert_eq!(info.metadata["summary"]["traversal_time"], "0.036");
    assert_eq!(info.metadata["pvc"]["unit:/pvc/state.sigma_dot"], "1/s");
    assert_eq!(info.metadata["pvc"]["problem"], "x = 1");
    assert_eq!(info.events.len(), 2);
    assert_eq!(info.events[1].level, 4);
    assert_eq!(info.events[1].message, "stopped");
}

#[test]
fn a_log_dropped_unfinished_is_still_a_valid_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("failed.mcap");
    {
        let mut log = RunLog::create(&path, &run_info()).unwrap();
        log.state(&PvcState { t: 0.1, ..PvcState::default() }).unwrap();
        log.event(0.1, Level::Error, "failed half way").unwrap();
        // dropped here without finish()
    }
    let info = inspect(&path).unwrap();
    assert_eq!(info.messages, 2);
    assert_eq!(info.events[0].message, "failed half way");
}

#[test]
fn nothing_is_visible_at_the_destination_before_finish() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let log = McapLog::new(LogFile::create(&path).unwrap(), &path).unwrap();
    assert!(!path.exists());
    log.finish().unwrap().commit().unwrap();
    assert!(path.exists());
    let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(names.len(), 1, "temporary file left behind: {names:?}");
}

#[test]
fn a_missing_directory_is_named_and_nothing_is_created() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("nope").join("run.mcap");
    let err = LogFile::create(&path).err().unwrap();
    assert!(matches!(err, LogError::MissingDirectory { .. }));
    assert!(err.to_string().contains("nope"), "{err}");
}

#[test]
fn negative_or_non_finite_times_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let mut log = RunLog::create(&dir.path().join("r.mcap"), &run_info()).unwrap();
    let err = log.state(&PvcState { t: f64::NAN, ..PvcState::default() }).unwrap_err();
    assert!(matches!(err, LogError::BadTime { .. }));
    assert!(log.state(&PvcState { t: -1.0, ..PvcState::default() }).is_err());
}

#[test]
fn a_log_written_into_memory_reads_back_the_same() {
    // the caller owns the I/O: any Write + Seek, here a buffer in memory
    let mut log = RunLog::new(std::io::Cursor::new(Vec::new()), "memory.mcap".as_ref(), &run_info()).unwrap();
    log.state(&PvcState { t: 0.25, sigma: 0.5, ..PvcState::default() }).unwrap();
    log.event(0.25, Level::Warning, "in memory").unwrap();
    let bytes = log.into_inner().unwrap().into_inner();
    let info = inspect_bytes(&bytes, "memory.mcap".as_ref()).unwrap();
    assert_eq!(info.messages, 2);
    assert_eq!(info.events[0].message, "in memory");
    assert_eq!(info.time_span, Some((0.25, 0.25)));
}
