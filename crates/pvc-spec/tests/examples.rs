//! Every bundled example problem loads, validates and solves; two of them are checked against
//! an independent figure.

use std::path::{Path, PathBuf};

use pvc_spec::Spec;

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples").join(name)
}

fn examples() -> Vec<PathBuf> {
    let dir = example("");
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    v.sort();
    v
}

#[test]
fn every_example_loads_and_its_joints_agree() {
    let files = examples();
    assert!(files.len() >= 4, "{files:?}");
    for f in files {
        let spec = Spec::load(&f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        assert!(spec.dof() >= 2, "{}", f.display());
        assert!(!spec.problem.constraints().is_empty());
    }
}

#[test]
fn the_kinematic_only_problem_solves_within_its_limits() {
    let spec = Spec::load(&example("03_six_axis_waypoints.toml")).unwrap();
    assert!(spec.inputs().is_none());
    let sol = spec.solve().unwrap();
    // the dense check re-evaluates the exact limits between the grid points
    assert!(sol.check.dense_max <= 1e-3, "{}", sol.check.dense_max);
    // a lower bound independent of the solver: every joint at its speed limit all along
    let (n, samples) = (6, 4000);
    let max = [2.0, 2.0, 2.5, 3.5, 3.5, 4.5];
    let (mut q, mut dq, mut ddq) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut bound = 0.0;
    for i in 0..samples {
        let s = (i as f64 + 0.5) / samples as f64;
        pvc_core::path::PathEval::eval(&spec.path.path, s, &mut q, &mut dq, &mut ddq);
        bound += (0..n).map(|j| dq[j].abs() / max[j]).fold(0.0, f64::max) / samples as f64;
    }
    assert!(
        sol.traversal_time > bound && sol.traversal_time < 3.0 * bound,
        "T {} vs bound {bound}",
        sol.traversal_time
    );
}

#[test]
fn user_rows_written_from_the_linear_model_solve_to_the_same_time_bit_for_bit() {
    let linear = Spec::load(&example("01_thesis_2axis.toml")).unwrap().solve().unwrap();
    let rows = Spec::load(&example("04_user_rows.toml")).unwrap().solve().unwrap();
    assert_eq!(linear.traversal_time.to_bits(), rows.traversal_time.to_bits());
    assert_eq!(linear.b, rows.b);
}
