//! The recorder logs what a run did, in log-time order, whatever the sink that ran it: every
//! period, the nominal profile interleaved by its own times, reason changes capped at
//! `MAX_TRANSITION_EVENTS` (stops always), and the end — read back by the mcap reader.

use std::io::Cursor;

use pvc_core::closed_loop::{NullSink, Outcome, RunMetrics, Sink, StepRecord};
use pvc_core::pvc::{PvcOutput, PvcSettings, Reason, MAX_DOF};
use pvc_log::{inspect_bytes, NominalPoint, Recorder, RunInfo, RunLog, RunSummary, MAX_TRANSITION_EVENTS};

fn record(k: u64, reason: Reason) -> StepRecord {
    let t = 0.004 * k as f64;
    let pvc = PvcOutput {
        sigma: t,
        sigma_dot: 1.0,
        sigma_ddot: 0.0,
        gamma: 1.0,
        u: 0.0,
        lower: -1.0,
        upper: 1.0,
        limits_active: reason == Reason::SaturatedHigh,
        limiting_joint: (reason == Reason::SaturatedHigh).then_some(1),
        v1: 1.0,
        v2: 0.0,
        reason,
    };
    let z = [0.0; MAX_DOF];
    StepRecord {
        k,
        t,
        sigma: t,
        sigma_dot: 1.0,
        pvc,
        dof: 2,
        q_ref: z,
        qd_ref: z,
        q: z,
        qd: z,
        q_meas: z,
        beta1: z,
        beta2: z,
        tau: z,
        joint_error: 0.0,
        tcp_error_mm: None,
        settling: false,
    }
}

#[test]
fn a_run_is_logged_in_time_order_with_capped_reason_events_and_its_end() {
    let mut log = RunLog::new(Cursor::new(Vec::new()), "run.mcap".as_ref(), &RunInfo::default()).unwrap();
    let nominal: Vec<NominalPoint> =
        (0..5).map(|i| NominalPoint { t: 0.1 * i as f64, s: 0.25 * i as f64, ..NominalPoint::default() }).collect();
    let mut rec = Recorder::new(Some(&mut log), nominal, &[-1.0, -1.0], &[1.0, 1.0], NullSink);
    rec.started(0.4, 0.4, &PvcSettings::default());
    let periods = 100;
    for k in 0..periods {
        // the reason flips every period: far more changes than are logged
        let reason = if k % 2 == 0 { Reason::Nominal } else { Reason::SaturatedHigh };
        rec.record(&record(k, reason));
    }
    let metrics = RunMetrics { outcome: Some(Outcome::ReachedEnd), traversal_time: 0.4, ..zero_metrics() };
    assert_eq!(rec.end(&metrics, 0.4, 1.0, 5.0), None);
    let (_, limiting, error) = rec.into_parts();
    assert!(error.is_none());
    assert_eq!(limiting, vec![0, periods / 2]);
    let bytes = log.into_inner().unwrap().into_inner();
    let info = inspect_bytes(&bytes, "run.mcap".as_ref()).unwrap();
    let count = |topic: &str| info.topics.iter().find(|t| t.topic == topic).map_or(0, |t| t.messages);
    assert_eq!(count("/pvc/state"), periods);
    assert_eq!(count("/profile/nominal"), 5);
    // started + MAX reason changes + the "not logged" note + the end
    assert_eq!(info.events.len(), MAX_TRANSITION_EVENTS + 3, "{:?}", info.events);
    assert!(info.events[0].message.starts_with("started"));
    assert!(info.events.last().unwrap().message.starts_with("reached the end"));
}

#[test]
fn a_run_that_timed_out_ends_with_an_error_event_and_its_summary_says_why() {
    let mut log = RunLog::new(Cursor::new(Vec::new()), "run.mcap".as_ref(), &RunInfo::default()).unwrap();
    let mut rec = Recorder::new(Some(&mut log), Vec::new(), &[-1.0], &[1.0], NullSink);
    rec.record(&record(0, Reason::Nominal));
    let metrics = RunMetrics { outcome: Some(Outcome::TimeLimit), traversal_time: 2.0, ..zero_metrics() };
    let failure = rec.end(&metrics, 1.0, 1.0, 2.0).expect("a failure");
    assert!(failure.contains("within t_max = 2 s"), "{failure}");
    let summary = RunSummary::new(&metrics, 1.0, 1.0, &[0], Some(failure.clone()), "rad/s");
    assert_eq!(summary.time_ratio, None);
    let entries = summary.entries();
    assert_eq!(entries["reached_end"], "false");
    assert_eq!(entries["outcome"], "time_limit");
    assert_eq!(entries["failure"], failure);
    let bytes = log.into_inner().unwrap().into_inner();
    let info = inspect_bytes(&bytes, "run.mcap".as_ref()).unwrap();
    assert_eq!(info.events.last().unwrap().level, 4);
}

fn zero_metrics() -> RunMetrics {
    RunMetrics {
        outcome: None,
        traversal_time: 0.0,
        time_ratio: None,
        steps: 0,
        max_joint_error: 0.0,
        max_joint_error_joint: 0,
        max_tcp_error_mm: None,
        max_tcp_error_settling_mm: None,
        limits_active_share: 0.0,
        final_gamma: 1.0,
        final_sigma: 0.0,
        reason_counts: [0; pvc_core::closed_loop::REASON_COUNT],
    }
}
