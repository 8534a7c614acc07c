//! User rows placed by `joints`: a row on one joint or on none, on a path of any number of
//! joints, against the same limit given as `velocity_limits`.

use std::path::Path;

use pvc_opt::rows::RowKind;
use pvc_spec::Spec;

/// The thesis's line: `f' = [4, 1]`, so `|q̇1| ≤ 0.8` is `ṡ ≤ 0.2`, i.e. `ṡ² ≤ 0.04`.
const LINE: &str = "[path]\nkind = \"line\"\nstart = [0.0, 0.0]\nend = [4.0, 1.0]\n";
const ACCEL: &str = "[[constraint]]\nkind = \"acceleration_limits\"\nmax = [1.0, 1.0]\n";
const GRID: &str = "[grid]\nintervals = 200\nrefinement = false\n";

/// A two-point CSV of `rows` rows, numbered (`m_1…`): `c_k = c`, `hi_k = hi`, the rest 0/-inf.
fn csv(rows: usize, c: f64, hi: f64) -> String {
    let names = ["m", "c", "d", "g", "lo", "hi"];
    let mut head = vec!["s".to_string()];
    for n in names {
        head.extend((1..=rows).map(|k| format!("{n}_{k}")));
    }
    let line = |s: f64| {
        let mut v = vec![s.to_string()];
        for n in names {
            let x = match n {
                "c" => c.to_string(),
                "lo" => "-inf".into(),
                "hi" => hi.to_string(),
                _ => "0".into(),
            };
            v.extend((0..rows).map(|_| x.clone()));
        }
        v.join(",")
    };
    format!("{}\n{}\n{}\n", head.join(","), line(0.0), line(1.0))
}

fn solve(rows_csv: &str, joints: &str) -> pvc_opt::Solution {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("rows.csv"), rows_csv).unwrap();
    let text = format!("{LINE}{ACCEL}[[constraint]]\nkind = \"user_rows\"\nfile = \"rows.csv\"\n{joints}\n{GRID}");
    Spec::parse(&text, &dir.path().join("p.toml")).unwrap().solve().unwrap()
}

fn reference() -> pvc_opt::Solution {
    let text = format!("{LINE}{ACCEL}[[constraint]]\nkind = \"velocity_limits\"\nmax = [0.8, 100.0]\n{GRID}");
    Spec::parse(&text, Path::new("p.toml")).unwrap().solve().unwrap()
}

#[test]
fn a_single_speed_row_on_no_joint_is_the_velocity_limit_it_stands_for() {
    let t_ref = reference().traversal_time;
    let sol = solve(&csv(1, 1.0, 0.04), "joints = [\"none\"]");
    assert!((sol.traversal_time - t_ref).abs() <= 1e-9 * t_ref, "{} vs {t_ref}", sol.traversal_time);
    let user = sol.binding.iter().flatten().find(|l| l.kind == RowKind::User).expect("the row binds");
    assert_eq!(user.to_string(), "user row 1");
}

#[test]
fn a_row_on_one_joint_of_two_is_labelled_with_it() {
    // on q2 (f' = 1): c = f'² = 1, |q̇2| ≤ 0.2 is again ṡ² ≤ 0.04
    let t_ref = reference().traversal_time;
    let sol = solve(&csv(1, 1.0, 0.04), "joints = [\"q2\"]\nrow_kind = \"velocity\"");
    assert!((sol.traversal_time - t_ref).abs() <= 1e-9 * t_ref);
    let label = sol.binding.iter().flatten().find(|l| l.kind == RowKind::Velocity).expect("the row binds");
    assert_eq!(label.to_string(), "q2 velocity");
}

fn error(rows_csv: &str, joints: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("rows.csv"), rows_csv).unwrap();
    let text = format!("{LINE}[[constraint]]\nkind = \"user_rows\"\nfile = \"rows.csv\"\n{joints}\n");
    Spec::parse(&text, &dir.path().join("p.toml")).unwrap_err().to_string()
}

#[test]
fn joints_beyond_the_path_a_wrong_count_and_a_tool_kind_are_refused() {
    let e = error(&csv(1, 1.0, 0.04), "joints = [\"q3\"]");
    assert!(e.contains("`constraint[1].joints`: `q3` is neither a joint of the path (q1…q2) nor `none`"), "{e}");
    let e = error(&csv(2, 1.0, 0.04), "joints = [\"none\"]");
    assert!(e.contains("2 rows, but `joints` lists 1"), "{e}");
    let e = error(&csv(1, 1.0, 0.04), "joints = [\"none\"]\nrow_kind = \"tool_speed\"");
    assert!(e.contains("row kind `tool_speed` is not for a user's rows on a joint"), "{e}");
}
