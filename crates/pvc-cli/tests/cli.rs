//! End-to-end tests of `pvc-cli`: both examples, and every kind of bad input (one clear
//! message, a non-zero exit, no output file). Grids are small so that debug builds stay fast.

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use predicates::prelude::*;

fn cli() -> Command {
    Command::cargo_bin("pvc-cli").expect("pvc-cli binary")
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The thesis's 2-axis problem (eq. 2.8–2.11) with a coarse grid.
const TWO_AXIS: &str = r#"
[path]
kind = "line"
start = [0.0, 0.0]
end = [4.0, 1.0]

[[constraint]]
kind = "linear"
mass = [[1.0, 0.0], [0.0, 1.5]]
damping = [[0.5, 0.0], [0.0, 0.3]]
input_max = [1.0, 1.0]

[grid]
intervals = 40
"#;

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// Only the files the test itself created are in `dir`.
fn assert_only(dir: &Path, names: &[&str]) {
    let mut found: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    found.sort();
    let mut want: Vec<String> = names.iter().map(|s| s.to_string()).collect();
    want.sort();
    assert_eq!(found, want, "unexpected files left in {}", dir.display());
}

/// Runs `solve` with `-o` and `--mcap` into `dir`, expecting failure with `code` and a
/// message matching all of `needles`; no output file may appear.
fn solve_fails(dir: &Path, problem: &Path, code: i32, needles: &[&str]) {
    let mut assert = cli()
        .arg("solve")
        .arg(problem)
        .arg("-o")
        .arg(dir.join("out.json"))
        .arg("--mcap")
        .arg(dir.join("out.mcap"))
        .assert()
        .failure()
        .code(code);
    for n in needles {
        assert = assert.stderr(predicate::str::contains(*n));
    }
    let stderr = String::from_utf8(assert.get_output().stderr.clone()).unwrap();
    assert_eq!(stderr.trim().lines().count(), 1, "one message expected, got:\n{stderr}");
    assert!(!dir.join("out.json").exists() && !dir.join("out.mcap").exists());
}

#[test]
fn thesis_2axis_time_matches_the_closed_form_phase_plane_solution() {
    // Joint 1 binds throughout (τ1 = 4(a + 0.5 v) = ±1): accelerate with s(v) = −2v − ln(1−2v),
    // brake with d(v) = 2v − ln(1+2v); they meet at 1 − 4v*² = e⁻¹, and
    // T = 2 ln((1+2v*)/(1−2v*)).
    let v = ((1.0 - (-1.0f64).exp()) / 4.0).sqrt();
    let t_exact = 2.0 * ((1.0 + 2.0 * v) / (1.0 - 2.0 * v)).ln();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r.json");
    cli()
        .arg("solve")
        .arg(repo().join("examples/01_thesis_2axis.toml"))
        .args(["--intervals", "100", "-q", "-o"])
        .arg(&out)
        .assert()
        .success();
    let r: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let t = r["traversal_time"].as_f64().unwrap();
    assert!((t - t_exact).abs() / t_exact < 0.02, "T = {t} s, closed form {t_exact} s");
    assert!(t >= t_exact * (1.0 - 1e-6), "a discrete profile cannot beat the continuous optimum: {t} < {t_exact}");
    assert_eq!(r["status"], "solved");
    for key in ["s", "v1", "v2", "tau"] {
        assert_eq!(r[key].as_array().unwrap().len(), 101, "{key}");
    }
    // the peak speed is v*
    let vmax = r["v1"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).fold(0.0, f64::max);
    assert!((vmax - v).abs() / v < 0.02, "peak v1 {vmax}, closed form {v}");
    // the estimate of T's discretisation error against the true one (pvc-opt's test: 0.76)
    let estimate = r["t_error_estimate"].as_f64().expect("an estimate in the result");
    let ratio = estimate / (r["time_optimal"].as_f64().unwrap() - t_exact);
    assert!((0.7..=1.0).contains(&ratio), "estimate {estimate} s, {ratio} of the error");
}

#[test]
fn the_solve_mcap_summary_carries_the_error_estimate_and_the_certificate() {
    let dir = tempfile::tempdir().unwrap();
    let (json, mcap) = (dir.path().join("r.json"), dir.path().join("s.mcap"));
    cli()
        .arg("solve")
        .arg(repo().join("examples/03_six_axis_waypoints.toml"))
        .args(["--intervals", "100", "-q", "-o"])
        .arg(&json)
        .arg("--mcap")
        .arg(&mcap)
        .assert()
        .success();
    let r: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let out = cli().arg("inspect").arg(&mcap).arg("--json").assert().success();
    let info: serde_json::Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    let summary = &info["metadata"]["summary"];
    let estimate: f64 = summary["t_error_estimate"].as_str().unwrap().parse().unwrap();
    assert_eq!(estimate, r["t_error_estimate"].as_f64().unwrap());
    assert!(estimate > 0.0, "a coarser grid is slower: {estimate}");
    assert_eq!(summary["optimality_certified"], r["optimality"]["certified"].to_string());
}

#[test]
fn a_sweep_answer_with_a_proven_gap_says_so_in_the_summary_and_the_json() {
    let dir = tempfile::tempdir().unwrap();
    // the fixture's path with the IRB140 joint models: at N = 1000 the sweep proves its
    // answer within 4.8e-6·T, and Auto keeps it (scp_tolerance)
    let problem = repo().join("tests/data/waypoints_joint_models.toml");
    let out = cli().arg("solve").arg(&problem).arg("--json").current_dir(dir.path()).assert().success();
    let j: serde_json::Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    assert_eq!((j["backend"].as_str(), j["status"].as_str()), (Some("reachability"), Some("solved")));
    let o = &j["optimality"];
    let (gap, lower, t) = (
        o["gap_bound"].as_f64().unwrap(),
        o["time_lower_bound"].as_f64().unwrap(),
        j["time_optimal"].as_f64().unwrap(),
    );
    assert_eq!(o["certified"], false);
    assert!(gap > 0.0 && gap <= 1e-5 * t && (lower + gap - t).abs() <= 1e-9 * t, "{o}");
    let text = cli().arg("solve").arg(&problem).current_dir(dir.path()).assert().success();
    let text = String::from_utf8_lossy(&text.get_output().stdout).into_owned();
    let line =
        format!("optimality: T* within {gap:.2e} s of the discrete optimum (the sweep's lower bound {lower:.4} s)");
    assert!(text.contains(&line), "{text}");
}

#[test]
fn thesis_2axis_simulation_follows_the_profile_and_writes_every_output() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let out = cli()
        .arg("simulate")
        .arg(repo().join("examples/01_thesis_2axis.toml"))
        .args(["--intervals", "60", "--json", "--mcap"])
        .arg(d.join("run.mcap"))
        .arg("--plot")
        .arg(d.join("plots"))
        .assert()
        .success();
    let summary: serde_json::Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    assert_eq!(summary["reached_end"], true);
    let ratio = summary["time_ratio"].as_f64().unwrap();
    assert!((0.97..1.05).contains(&ratio), "T/T* = {ratio}");
    for f in ["plots/simulate.svg", "plots/simulate.png", "run.mcap"] {
        assert!(d.join(f).metadata().unwrap().len() > 1000, "{f}");
    }
    cli()
        .arg("inspect")
        .arg(d.join("run.mcap"))
        .assert()
        .success()
        .stdout(predicate::str::contains("/pvc/state").and(predicate::str::contains("/profile/nominal")));
}

#[test]
fn the_six_axis_example_simulates_to_the_end_with_its_own_settings() {
    // kinematic only: double integrators at the profile's own acceleration limits; its
    // [simulate.pvc] alpha is what lets the PVC reach the end (α = 0 stalls at σ = 0.987)
    let out =
        cli().arg("simulate").arg(repo().join("examples/03_six_axis_waypoints.toml")).arg("--json").assert().success();
    let summary: serde_json::Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    assert_eq!(summary["reached_end"], true, "{summary}");
    let ratio = summary["time_ratio"].as_f64().unwrap();
    assert!((1.0..1.05).contains(&ratio), "T/T* = {ratio}");
}

#[test]
fn the_simulation_summary_names_the_joint_of_the_largest_error_as_the_json_does() {
    let run = |json: bool| {
        let mut c = cli();
        c.arg("simulate").arg(repo().join("examples/01_thesis_2axis.toml")).args(["--intervals", "60"]);
        if json {
            c.arg("--json");
        }
        String::from_utf8_lossy(&c.assert().success().get_output().stdout).into_owned()
    };
    let joint =
        serde_json::from_str::<serde_json::Value>(&run(true)).unwrap()["max_joint_error_joint"].as_u64().unwrap();
    let text = run(false);
    // 1-based in both, one of the example's 2 joints (the text once said q3)
    assert!((1..=2).contains(&joint), "{joint}");
    assert!(text.contains(&format!(" rad (q{joint})")), "{text}");
}

#[test]
fn a_second_order_result_file_carries_its_delta_and_is_simulated_from() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // the welding example (URDF torques, tool speed) with its robot file by absolute path
    let text = std::fs::read_to_string(repo().join("examples/05_weld_urdf.toml")).unwrap();
    let urdf = repo().join("examples/robots/irb140.urdf").canonicalize().unwrap();
    let text = text
        .replace("\"robots/irb140.urdf\"", &format!("{:?}", urdf.display().to_string()))
        .replace("[grid]", "[grid]\ndiscretisation = \"second_order\"");
    std::fs::write(d.join("weld.toml"), text).unwrap();
    let out = cli()
        .arg("solve")
        .arg(d.join("weld.toml"))
        .args(["--intervals", "100", "-o"])
        .arg(d.join("r.json"))
        .assert()
        .success();
    assert!(String::from_utf8_lossy(&out.get_output().stdout).contains("(second order)"));
    let r: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(d.join("r.json")).unwrap()).unwrap();
    let (n, delta) = (r["intervals"].as_u64().unwrap() as usize, r["delta"].as_array().unwrap());
    assert_eq!((r["discretisation"].as_str(), delta.len()), (Some("second_order"), n));
    assert!(delta.iter().any(|x| x.as_f64().unwrap().abs() > 0.0));
    // read back: its traversal time is the exact time of (s, b, delta); the time of (s, b)
    // alone differs by more than the reader's tolerance (1e-6), so the reader needs delta
    let f = |k: &str| -> Vec<f64> { r[k].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect() };
    let (s, b, t) = (f("s"), f("b"), r["traversal_time"].as_f64().unwrap());
    let linear: f64 = (0..n).map(|k| 2.0 * (s[k + 1] - s[k]) / (b[k].max(0.0).sqrt() + b[k + 1].max(0.0).sqrt())).sum();
    assert!((linear - t).abs() > 1e-6 * t, "{linear} vs {t}");
    let sim = cli()
        .arg("simulate")
        .arg(d.join("weld.toml"))
        .arg("--result")
        .arg(d.join("r.json"))
        .arg("--json")
        .assert()
        .success();
    let summary: serde_json::Value = serde_json::from_slice(&sim.get_output().stdout).unwrap();
    assert_eq!(summary["reached_end"], true);
    assert_eq!(summary["nominal_traversal_time"].as_f64(), r["traversal_time"].as_f64());
}

#[test]
fn irb140_example_solves_and_simulates_from_its_result_file() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let example = repo().join("examples/02_irb140.toml");
    cli()
        .arg("solve")
        .arg(&example)
        .args(["--intervals", "50", "-o"])
        .arg(d.join("r.json"))
        .arg("--csv")
        .arg(d.join("p.csv"))
        .arg("--plot")
        .arg(d)
        .assert()
        .success()
        .stdout(predicate::str::contains("T = ").and(predicate::str::contains("binding")));
    let csv = std::fs::read_to_string(d.join("p.csv")).unwrap();
    assert!(csv.starts_with("s,t,v1,v2,b,tau_q1"));
    // one row per grid point (the grid may have been refined beyond --intervals) plus the header
    let result: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(d.join("r.json")).unwrap()).unwrap();
    let points = result["s"].as_array().unwrap().len();
    assert!(points >= 51, "at least the 50 intervals asked for");
    assert_eq!(csv.lines().count(), points + 1);
    let out = cli()
        .arg("simulate")
        .arg(&example)
        .arg("--result")
        .arg(d.join("r.json"))
        .args(["--model-error", "1=0.8", "--json", "--mcap"])
        .arg(d.join("run.mcap"))
        .assert()
        .success();
    let s: serde_json::Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    assert_eq!(s["reached_end"], true);
    // a weaker joint 1 cannot be faster than the optimum for the nominal model
    assert!(s["time_ratio"].as_f64().unwrap() > 1.0);
    assert!(s["max_tcp_error"].as_f64().unwrap() > 0.0);
}

#[test]
fn a_missing_problem_file_is_named() {
    let dir = tempfile::tempdir().unwrap();
    solve_fails(dir.path(), &dir.path().join("nope.toml"), 2, &["nope.toml", "cannot read problem file"]);
    assert_only(dir.path(), &[]);
}

#[test]
fn malformed_toml_gives_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "bad.toml", "[path]\nkind = \"line\"\nstart = [0.0, \n");
    solve_fails(dir.path(), &p, 2, &["bad.toml:3:14", "unclosed array"]);
    assert_only(dir.path(), &["bad.toml"]);
}

#[test]
fn an_unknown_field_is_an_error_not_ignored() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "p.toml", &TWO_AXIS.replace("intervals = 40", "intervals = 40\nintervalz = 3"));
    let line = TWO_AXIS.lines().position(|l| l.starts_with("intervals =")).unwrap() + 2;
    let at = format!("p.toml:{line}:1");
    solve_fails(dir.path(), &p, 2, &["unknown field `intervalz`", &at, "did you mean `intervals`?"]);
}

#[test]
fn a_problem_in_the_old_format_points_at_the_new_one() {
    let dir = tempfile::tempdir().unwrap();
    let old = "[path]\nkind = \"line\"\nstart = [0.0]\nend = [1.0]\n\n[model]\nkind = \"linear\"\n";
    let p = write(dir.path(), "old.toml", old);
    solve_fails(dir.path(), &p, 2, &["old.toml:6:2", "`model`", "[[constraint]]", "docs/problem-format.md"]);
}

#[test]
fn a_misspelt_constraint_kind_gets_a_suggestion() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "p.toml", &TWO_AXIS.replace("kind = \"linear\"", "kind = \"lineer\""));
    solve_fails(dir.path(), &p, 2, &["unknown variant `lineer`", "did you mean `linear`?"]);
}

#[test]
fn a_kinematic_only_problem_solves_from_the_command_line() {
    let out = cli()
        .arg("solve")
        .arg(repo().join("examples/03_six_axis_waypoints.toml"))
        .args(["--intervals", "100", "--json"])
        .assert()
        .success();
    let s: serde_json::Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    assert_eq!(s["dof"], 6);
    assert_eq!(s["status"], "solved");
    let rows: Vec<&str> = s["binding"].as_array().unwrap().iter().map(|b| b["row"].as_str().unwrap()).collect();
    assert!(rows.iter().all(|r| r.starts_with("acceleration q") || r.starts_with("velocity q")), "{rows:?}");
}

#[test]
fn a_tolerance_of_one_or_more_is_refused_where_it_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "p.toml", &format!("{TWO_AXIS}\n[solver]\nscp_tolerance = 1.0\n"));
    solve_fails(dir.path(), &p, 2, &["p.toml:", "solver.scp_tolerance", "(0, 1)"]);
}

#[test]
fn a_second_dynamics_model_is_refused_naming_both() {
    let dir = tempfile::tempdir().unwrap();
    let second = "\n[[constraint]]\nkind = \"joint_models\"\ngain = [1.0, 1.0]\ntime_constant = [0.1, 0.1]\ninput_max = [1.0, 1.0]\n";
    let p = write(dir.path(), "p.toml", &format!("{TWO_AXIS}{second}"));
    solve_fails(dir.path(), &p, 2, &["constraint[2].kind", "constraint[1] is already one"]);
}

#[test]
fn a_missing_field_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "p.toml", &TWO_AXIS.replace("input_max = [1.0, 1.0]\n", ""));
    solve_fails(dir.path(), &p, 2, &["missing field `input_max`"]);
}

#[test]
fn a_csv_with_a_bad_row_names_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let mut csv = String::from("q1,q2\n");
    for k in 0..50 {
        csv += &format!("{},{}\n", k as f64 * 0.01, k as f64 * 0.02);
    }
    csv = csv.replace("0.1,0.2\n", "0.1,zero\n"); // row k = 10 is on line 12
    write(dir.path(), "path.csv", &csv);
    let problem = TWO_AXIS.replace(
        "kind = \"line\"\nstart = [0.0, 0.0]\nend = [4.0, 1.0]",
        "kind = \"csv\"\nfile = \"path.csv\"\ntolerance = 1e-3",
    );
    let p = write(dir.path(), "p.toml", &problem);
    solve_fails(dir.path(), &p, 2, &["path.csv", "line 12", "q2", "not a number"]);
}

#[test]
fn a_joint_count_mismatch_between_path_and_model_is_reported() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "p.toml", &TWO_AXIS.replace("end = [4.0, 1.0]", "end = [4.0, 1.0, 2.0]"));
    solve_fails(dir.path(), &p, 2, &["path.end", "3 entries", "2 joints"]);
    let p = write(dir.path(), "q.toml", &TWO_AXIS.replace("input_max = [1.0, 1.0]", "input_max = [1.0, 1.0, 1.0]"));
    solve_fails(dir.path(), &p, 2, &["`constraint[1].input_max`", "3 entries", "2 joints"]);
}

#[test]
fn non_finite_numbers_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "p.toml", &TWO_AXIS.replace("end = [4.0, 1.0]", "end = [nan, 1.0]"));
    solve_fails(dir.path(), &p, 2, &["`path.end`", "q1", "not a finite number"]);
    let p = write(dir.path(), "q.toml", &TWO_AXIS.replace("input_max = [1.0, 1.0]", "input_max = [1.0, inf]"));
    solve_fails(dir.path(), &p, 2, &["`constraint[1].input_max`", "q2"]);
}

#[test]
fn a_lower_limit_not_below_the_upper_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(
        dir.path(),
        "p.toml",
        &TWO_AXIS.replace("input_max = [1.0, 1.0]", "input_max = [1.0, 1.0]\ninput_min = [-1.0, 1.0]"),
    );
    solve_fails(dir.path(), &p, 2, &["`constraint[1].input_min`", "q2", "lower limit 1 ≥ upper limit 1"]);
}

#[test]
fn an_infeasible_problem_says_where_and_which_joint() {
    let dir = tempfile::tempdir().unwrap();
    // at ṡ = 10 the damping alone needs |τ1| = 4·0.5·10 = 20 > 1 at s = 0
    let p = write(dir.path(), "p.toml", &format!("{TWO_AXIS}\n[boundary]\nstart_speed = 10.0\n"));
    solve_fails(dir.path(), &p, 3, &["infeasible", "s = 0.0000", "q"]);
}

#[test]
fn an_mcap_path_in_a_missing_directory_fails_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "p.toml", TWO_AXIS);
    let mcap = dir.path().join("no_such_dir").join("run.mcap");
    cli()
        .arg("simulate")
        .arg(&p)
        .arg("--mcap")
        .arg(&mcap)
        .assert()
        .failure()
        .code(2)
        .stderr(predicate::str::contains("no_such_dir").and(predicate::str::contains("does not exist")));
    assert_only(dir.path(), &["p.toml"]);
}

#[test]
fn a_run_that_fails_half_way_leaves_a_finished_mcap_with_the_error() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "p.toml", TWO_AXIS);
    let mcap = dir.path().join("run.mcap");
    cli()
        .arg("simulate")
        .arg(&p)
        .args(["--t-max", "1.0", "--mcap"])
        .arg(&mcap)
        .assert()
        .failure()
        .code(4)
        .stderr(predicate::str::contains("did not reach the end"));
    let out = cli().arg("inspect").arg(&mcap).arg("--json").assert().success();
    let info: serde_json::Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    let last = info["events"].as_array().unwrap().last().unwrap().clone();
    assert_eq!(last["level"], 4);
    assert!(last["message"].as_str().unwrap().contains("did not reach the end"));
    assert_eq!(info["metadata"]["summary"]["reached_end"], "false");
    assert_only(dir.path(), &["p.toml", "run.mcap"]);
}

#[test]
fn inspect_refuses_a_file_that_is_not_a_finished_mcap() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "x.mcap", "not an mcap file");
    cli()
        .arg("inspect")
        .arg(&p)
        .assert()
        .failure()
        .code(2)
        .stderr(predicate::str::contains("x.mcap").and(predicate::str::contains("not a readable, finished MCAP")));
}

#[test]
fn a_result_file_for_another_problem_is_refused_before_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "p.toml", TWO_AXIS);
    let r = dir.path().join("r.json");
    cli().arg("solve").arg(&p).arg("-q").arg("-o").arg(&r).assert().success();
    let three = write(
        dir.path(),
        "three.toml",
        &TWO_AXIS
            .replace("start = [0.0, 0.0]", "start = [0.0, 0.0, 0.0]")
            .replace("end = [4.0, 1.0]", "end = [4.0, 1.0, 1.0]")
            .replace("[[1.0, 0.0], [0.0, 1.5]]", "[[1.0, 0.0, 0.0], [0.0, 1.5, 0.0], [0.0, 0.0, 1.0]]")
            .replace("[[0.5, 0.0], [0.0, 0.3]]", "[[0.5, 0.0, 0.0], [0.0, 0.3, 0.0], [0.0, 0.0, 0.3]]")
            .replace("input_max = [1.0, 1.0]", "input_max = [1.0, 1.0, 1.0]"),
    );
    cli()
        .arg("simulate")
        .arg(&three)
        .arg("--result")
        .arg(&r)
        .arg("--mcap")
        .arg(dir.path().join("run.mcap"))
        .assert()
        .failure()
        .code(2)
        .stderr(predicate::str::contains("r.json").and(predicate::str::contains("2 joints")));
    assert!(!dir.path().join("run.mcap").exists());
}

#[test]
fn a_refinement_target_that_is_not_met_is_a_failed_solve_with_no_output() {
    // one refinement round cannot bring a 20-interval grid to a 1e-12 dense violation
    let dir = tempfile::tempdir().unwrap();
    let example = std::fs::read_to_string(repo().join("examples/03_six_axis_waypoints.toml")).unwrap();
    let head = example.split("[grid]").next().unwrap();
    let grid = "[grid]\nintervals = 20\n\n[grid.refinement]\ntarget = 1e-12\nmax_rounds = 1\n";
    let problem = write(dir.path(), "p.toml", &format!("{head}{grid}"));
    let out = dir.path().join("r.json");
    cli()
        .args(["solve", problem.to_str().unwrap(), "-o", out.to_str().unwrap()])
        .assert()
        .code(3)
        .stderr(predicate::str::contains("status refinement_target_missed"));
    assert!(!out.exists(), "no result is written for a target that was not met");
}
