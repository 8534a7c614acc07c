//! `pvc-cli solve --plan` refuses, before solving and writing anything, a problem whose model
//! a plan cannot carry (a coupled linear model), naming the model and its constraint.

use assert_cmd::Command;

const COUPLED: &str = r#"
[path]
kind = "line"
start = [0.0, 0.0]
end = [1.0, 0.5]

[[constraint]]
kind = "velocity_limits"
max = [2.0, 2.0]

[[constraint]]
kind = "linear"
mass = [[1.0, 0.2], [0.2, 1.5]]
damping = [[0.5, 0.0], [0.0, 0.3]]
input_max = [1.0, 1.0]
"#;

#[test]
fn a_model_a_plan_cannot_carry_is_refused_before_any_output() {
    let dir = tempfile::tempdir().unwrap();
    let problem = dir.path().join("coupled.toml");
    std::fs::write(&problem, COUPLED).unwrap();
    let (plan, json) = (dir.path().join("x.plan"), dir.path().join("r.json"));
    let out = Command::cargo_bin("pvc-cli")
        .unwrap()
        .args(["solve", problem.to_str().unwrap(), "--plan", plan.to_str().unwrap(), "-o", json.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("`constraint[2].kind`") && stderr.contains("`linear` model"), "{stderr}");
    assert!(!plan.exists() && !json.exists(), "nothing written");
}
