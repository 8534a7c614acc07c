//! The driver example as it runs: two processes (`pvc-driver robot`, `pvc-driver drive`) on
//! UDP loopback at 250 Hz with the short 6-axis line plan (T* = 1.43 s). It reaches the end
//! and logs every period to MCAP; with 5 % of the packets dropped each way it still reaches
//! the end with the feed-forward input within its limits and no setpoint jump; a killed
//! robot process leads to a fault stop along the path.
//!
//! The tests run one at a time, and the driver treats a measurement as stale after 0.1 s
//! (the example's default is 0.02 s): this machine's two cores are shared with parallel
//! compiles, which can starve both processes for tens of milliseconds.

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::Duration;

use serde_json::Value;

const BIN: &str = env!("CARGO_BIN_EXE_pvc-driver");

/// One loopback run at a time.
static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn serial() -> std::sync::MutexGuard<'static, ()> {
    SERIAL.lock().unwrap_or_else(|e| e.into_inner())
}

fn line_plan(dir: &Path) -> PathBuf {
    let file = dir.join("line.plan");
    std::fs::write(&file, pvc_driver_example::plans::line_plan(200).unwrap()).unwrap();
    file
}

/// Starts the robot and returns it with the address it listens on.
fn robot(plan: &Path, drop: f64) -> (Child, String) {
    let mut child = Command::new(BIN)
        .args(["robot", "--plan"])
        .arg(plan)
        .args(["--drop", &drop.to_string()])
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stdout.as_mut().unwrap()).read_line(&mut line).unwrap();
    let addr = line.trim().strip_prefix("listening ").expect("robot prints its address").to_string();
    (child, addr)
}

fn drive(plan: &Path, addr: &str, extra: &[&str]) -> Child {
    Command::new(BIN)
        .args(["drive", "--plan"])
        .arg(plan)
        .args(["--robot", addr, "--max-time", "10", "--max-age", "0.1"])
        .args(extra)
        .stdout(Stdio::piped())
        .spawn()
        .unwrap()
}

fn summary(child: Child) -> (Option<i32>, Value) {
    let out = child.wait_with_output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    (out.status.code(), serde_json::from_str(text.trim()).unwrap_or_else(|e| panic!("{e}: {text}")))
}

fn assert_setpoints_within_limits(s: &Value) {
    assert!(s["max_input_excess"].as_f64().unwrap() <= 1e-12, "input beyond its limits: {s}");
    assert!(s["max_setpoint_step_error"].as_f64().unwrap() < 1e-9, "a setpoint jump: {s}");
}

#[test]
fn the_driver_reaches_the_end_on_loopback_and_logs_every_period() {
    let _one_at_a_time = serial();
    let dir = tempfile::tempdir().unwrap();
    let plan = line_plan(dir.path());
    let (mut robot, addr) = robot(&plan, 0.0);
    let mcap = dir.path().join("run.mcap");
    let (code, s) = summary(drive(&plan, &addr, &["--mcap", mcap.to_str().unwrap()]));
    robot.wait().unwrap();
    assert_eq!((code, s["outcome"].as_str()), (Some(0), Some("reached_end")), "{s}");
    assert_eq!(s["final_sigma"].as_f64(), Some(1.0));
    assert_setpoints_within_limits(&s);
    let info = pvc_log::inspect(&mcap).unwrap();
    assert_eq!(info.messages as u64, s["periods"].as_u64().unwrap() + 1, "one message a period and a summary");
}

#[test]
fn with_five_percent_of_packets_dropped_the_driver_still_reaches_the_end_without_a_jump() {
    let _one_at_a_time = serial();
    let dir = tempfile::tempdir().unwrap();
    let plan = line_plan(dir.path());
    let (mut robot, addr) = robot(&plan, 0.05);
    let (code, s) = summary(drive(&plan, &addr, &["--drop", "0.05"]));
    robot.wait().unwrap();
    assert_eq!((code, s["outcome"].as_str()), (Some(0), Some("reached_end")), "{s}");
    assert!(s["lost_packets"].as_u64().unwrap() > 0, "packets were dropped: {s}");
    assert_setpoints_within_limits(&s);
}

#[test]
fn a_killed_robot_process_leads_to_a_fault_stop_along_the_path() {
    let _one_at_a_time = serial();
    let dir = tempfile::tempdir().unwrap();
    let plan = line_plan(dir.path());
    let (mut robot, addr) = robot(&plan, 0.0);
    let driver = drive(&plan, &addr, &[]);
    std::thread::sleep(Duration::from_millis(600));
    robot.kill().unwrap();
    robot.wait().unwrap();
    let (code, s) = summary(driver);
    assert_eq!(
        (code, s["outcome"].as_str(), s["final_state"].as_str()),
        (Some(3), Some("fault_stop"), Some("fault_stopped")),
        "{s}"
    );
    let sigma = s["final_sigma"].as_f64().unwrap();
    assert!(sigma > 0.0 && sigma < 1.0, "stopped on the way: σ = {sigma}");
    assert!(s["fault_periods"].as_u64().unwrap() > 0);
    assert_setpoints_within_limits(&s);
}
