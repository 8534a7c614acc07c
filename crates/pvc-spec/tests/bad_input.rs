//! Bad problem files are refused with one message that locates the key: file, line, column,
//! dotted key, joint `q1…qn` — and nothing is solved.

use std::path::Path;

use pvc_spec::{SimOverrides, Spec, SpecError};

const LINE: &str = "[path]\nkind = \"line\"\nstart = [0.0, 0.0]\nend = [4.0, 1.0]\n";

fn error(text: &str) -> String {
    match Spec::parse(text, Path::new("p.toml")) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn a_wrong_joint_count_names_the_constraint_key_and_its_line() {
    let text = format!("{LINE}\n[[constraint]]\nkind = \"velocity_limits\"\nmax = [1.0, 1.0, 1.0]\n");
    assert_eq!(error(&text), "p.toml:8:1: `constraint[1].max`: has 3 entries but the path has 2 joints");
}

#[test]
fn the_second_table_of_the_list_is_counted_from_one() {
    let text = format!(
        "{LINE}\n[[constraint]]\nkind = \"velocity_limits\"\nmax = [1.0, 1.0]\n\n[[constraint]]\nkind = \"acceleration_limits\"\nmax = [1.0, 2.0]\nmin = [-1.0, 3.0]\n"
    );
    let e = error(&text);
    assert!(e.starts_with("p.toml:13:1: `constraint[2].min`: q2: lower limit 3 ≥ upper limit 2"), "{e}");
}

#[test]
fn no_constraint_is_an_error_that_lists_the_kinds() {
    let e = error(LINE);
    assert!(e.contains("`constraint`") && e.contains("velocity_limits, acceleration_limits"), "{e}");
}

#[test]
fn an_unknown_key_gets_the_closest_name() {
    let text = format!("{LINE}\n[[constraint]]\nkind = \"velocity_limits\"\nmaxx = [1.0, 1.0]\n");
    let e = error(&text);
    assert!(e.contains("unknown field `maxx`") && e.ends_with("did you mean `max`?"), "{e}");
}

#[test]
fn an_unknown_name_in_a_value_gets_the_closest_name() {
    let text = format!(
        "{LINE}\n[[constraint]]\nkind = \"velocity_limits\"\nmax = [1.0, 1.0]\n\n[simulate.pvc]\nintegrator = \"exakt\"\n"
    );
    let spec = Spec::parse(&text, Path::new("p.toml")).unwrap();
    // a kinematic problem has no plant: the model is named first
    let e = spec.simulation(&SimOverrides::default()).unwrap_err().to_string();
    assert!(e.contains("`constraint`") && e.contains("no plant"), "{e}");
    let text = text.replace(
        "kind = \"velocity_limits\"\nmax = [1.0, 1.0]",
        "kind = \"linear\"\nmass = [1.0, 1.5]\ndamping = [0.5, 0.3]\ninput_max = [1.0, 1.0]",
    );
    let e = Spec::parse(&text, Path::new("p.toml")).unwrap().simulation(&SimOverrides::default()).unwrap_err();
    assert!(matches!(e, SpecError::Invalid { line: 13, column: 1, .. }), "{e:?}");
    let e = e.to_string();
    assert!(
        e.contains("`simulate.pvc.integrator`: `exakt` is not one of") && e.ends_with("did you mean `exact`?"),
        "{e}"
    );
}

#[test]
fn a_user_rows_file_with_a_bad_header_names_the_file_and_column() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("rows.csv"), "s,m_q1,c_q1,d_q1,g_q1,lo_q1,hi_q2\n0,1,0,0,0,-1,1\n1,1,0,0,0,-1,1\n")
        .unwrap();
    let text = "[path]\nkind = \"line\"\nstart = [0.0]\nend = [1.0]\n[[constraint]]\nkind = \"user_rows\"\nfile = \"rows.csv\"\n";
    let e = Spec::parse(text, &dir.path().join("p.toml")).unwrap_err().to_string();
    assert!(e.contains("rows.csv: line 1: header column 7 is `hi_q2`, expected `hi_q1`"), "{e}");
}

#[test]
fn user_rows_for_another_joint_count_are_refused_at_the_file_key() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("rows.csv"), "s,m_q1,c_q1,d_q1,g_q1,lo_q1,hi_q1\n0,1,0,0,0,-1,1\n1,1,0,0,0,-1,1\n")
        .unwrap();
    let text = format!("{LINE}[[constraint]]\nkind = \"user_rows\"\nfile = \"rows.csv\"\n");
    let e = Spec::parse(&text, &dir.path().join("p.toml")).unwrap_err().to_string();
    assert!(e.contains(":7:1: `constraint[1].file`: rows.csv has rows for 1 joints but the path has 2"), "{e}");
}

#[test]
fn an_interval_count_beyond_the_documented_limit_is_refused_before_any_allocation() {
    let text =
        format!("{LINE}[[constraint]]\nkind = \"velocity_limits\"\nmax = [1.0, 1.0]\n[grid]\nintervals = 100000000\n");
    let e = error(&text);
    assert!(e.contains("`grid.intervals`: is 100000000; the limit is 20000"), "{e}");
}

/// A setting in a problem file and the same value handed to the library: `(table, key, value,
/// the library's setting, the words of the rule)`.
type SettingCase = (&'static str, &'static str, &'static str, fn(&mut pvc_opt::SolveSettings), &'static str);

const SETTING_CASES: [SettingCase; 8] = [
    ("solver", "solver_tolerance", "5.0", |s| s.solver_tolerance = 5.0, "must be in (0, 1)"),
    ("solver", "scp_tolerance", "1.0", |s| s.scp_tolerance = 1.0, "must be in (0, 1)"),
    ("solver", "feasibility_tolerance", "-1.0", |s| s.feasibility_tolerance = -1.0, "must be > 0"),
    ("solver", "scp_max_iterations", "10001", |s| s.scp_max_iterations = 10_001, "is 10001; the limit is 10000"),
    ("grid", "dense_factor", "0", |s| s.dense_factor = 0, "is 0; must be at least 1"),
    ("grid.refinement", "max_rounds", "101", |s| s.refinement.as_mut().unwrap().max_rounds = 101, "the limit is 100"),
    ("smoothing", "time_slack", "2.0", |s| s.smoothing = Some(eps(2.0)), "must be in (0, 1] (at most T = 2·T*)"),
    ("smoothing", "weight_input", "-1.0", |s| s.smoothing = Some(weight_input(-1.0)), "must be ≥ 0"),
];

fn eps(epsilon: f64) -> pvc_opt::SmoothingSettings {
    pvc_opt::SmoothingSettings { epsilon, ..Default::default() }
}

fn weight_input(weight_input: f64) -> pvc_opt::SmoothingSettings {
    pvc_opt::SmoothingSettings { weight_input, ..Default::default() }
}

const VELOCITY: &str = "[[constraint]]\nkind = \"velocity_limits\"\nmax = [1.0, 1.0]\n";

#[test]
fn a_bad_setting_gets_the_same_verdict_and_range_in_the_file_and_the_library() {
    let good = Spec::parse(&format!("{LINE}{VELOCITY}"), Path::new("p.toml")).unwrap();
    for (table, key, value, set, words) in SETTING_CASES {
        let e = error(&format!("{LINE}{VELOCITY}[{table}]\n{key} = {value}\n"));
        let dotted = format!("`{table}.{key}`");
        assert!(e.starts_with("p.toml:") && e.contains(&dotted) && e.contains(words), "{e}");
        let mut st = good.settings;
        set(&mut st);
        let lib = pvc_opt::solve(&good.problem, &st).unwrap_err();
        assert!(matches!(lib, pvc_opt::SolveError::InvalidSettings { .. }), "{key}: {lib:?}");
        assert!(lib.to_string().contains(words), "{lib}");
    }
}

#[test]
fn one_interval_is_accepted_by_the_file_as_by_the_library() {
    // `intervals` is the least N (the grid built from the path may have more); from a moving
    // start one interval is a profile
    let text = format!("{LINE}{VELOCITY}[boundary]\nstart_speed = 0.2\nend_speed = 0.2\n[grid]\nintervals = 1\n");
    let spec = Spec::parse(&text, Path::new("p.toml")).unwrap();
    assert_eq!(spec.settings.intervals, 1);
    assert!(spec.solve().unwrap().traversal_time.is_finite());
    let e = error(&format!("{LINE}{VELOCITY}[grid]\nintervals = 0\n"));
    assert!(e.contains("`grid.intervals`: is 0; must be at least 1"), "{e}");
}
