//! `pvc-cli simulate` runs every model a problem file can hold (pvc-spec's loop): with no
//! model error and no noise, the kinematic-only (double integrator) and the coupled linear
//! problem follow their time-optimal profile, T/T* within 0.5 %, and name their inputs' unit.

use std::path::{Path, PathBuf};

use assert_cmd::Command;

fn problem(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../pvc-spec/tests/problems").join(name)
}

fn simulate(name: &str) -> serde_json::Value {
    let out = Command::cargo_bin("pvc-cli").unwrap().arg("simulate").arg(problem(name)).args(["--json", "-q"]).assert();
    let out = out.success().get_output().stdout.clone();
    serde_json::from_slice(&out).expect("JSON summary")
}

fn assert_on_profile(name: &str, unit: &str) {
    let s = simulate(name);
    assert_eq!(s["outcome"], "reached_end", "{name}: {s}");
    let ratio = s["time_ratio"].as_f64().unwrap();
    assert!((ratio - 1.0).abs() < 0.005, "{name}: T/T* = {ratio}");
    assert_eq!(s["input_unit"], unit, "{name}");
}

#[test]
fn a_kinematic_only_problem_file_simulates_as_double_integrators_on_its_profile() {
    assert_on_profile("sim_kinematic.toml", "rad/s²");
}

#[test]
fn a_coupled_linear_problem_file_simulates_on_its_profile() {
    assert_on_profile("sim_linear.toml", "input unit");
}

#[test]
fn a_kinematic_problem_without_acceleration_limits_is_refused_naming_the_constraint() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(problem("sim_kinematic.toml")).unwrap();
    let text =
        text.replace("[[constraint]]\nkind = \"acceleration_limits\"\nmax = [2.0, 3.0, 4.0]        # rad/s²", "");
    let file = dir.path().join("p.toml");
    std::fs::write(&file, text).unwrap();
    let mcap = dir.path().join("run.mcap");
    let out = Command::cargo_bin("pvc-cli").unwrap().arg("simulate").arg(&file).arg("--mcap").arg(&mcap).assert();
    let err = String::from_utf8(out.failure().get_output().stderr.clone()).unwrap();
    assert!(err.contains("`constraint`") && err.contains("acceleration_limits"), "{err}");
    assert!(!mcap.exists(), "bad input writes no log");
}
