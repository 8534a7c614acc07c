//! URDF robot benchmarks (issue 12) on the bundled IRB140 URDF (6 joints) along the weld
//! seam of `crates/pvc-opt/examples/weld_urdf.rs` (a 0.4 m line by IK, 41 waypoints), with
//! torque limits by inverse dynamics (3 RNEA passes per point), the URDF's joint speed limits
//! and a 0.1 m/s tool speed limit, N = 1 000 intervals:
//!
//! - `robot_rnea/{configuration, rnea, path_torque_terms}`: one `set_configuration` (6
//!   placements), one RNEA with gravity, the fused 3-RNEA pass of the torque rows;
//! - `robot_rows/nodes`: path evaluation and every row at the N + 1 nodes (the row producers'
//!   own cost);
//! - `robot_rows/grid_rows`: `Problem::grid_rows`, which also evaluates the `b`-only rows
//!   (joint and tool speed; the torque rows skip it) at the 9 interior chord samples of each
//!   interval;
//! - `robot_solve/reachability`: the whole `solve` with the reachability backend (rows, sweep,
//!   the collocation check and the 10× dense check; refinement on, not triggered here).
//!
//! Run: `cargo bench -p pvc-benches --bench robot_rows`. Figures: `benches/README.md`.

use std::hint::black_box;
use std::sync::Arc;

use criterion::{criterion_group, criterion_main, Criterion};
use pvc_core::path::PathEval;
use pvc_opt::path::CubicSpline;
use pvc_opt::robot::{urdf_velocity_limits, RobotModel, ToolFrame, ToolSpeedLimit, TorqueLimits};
use pvc_opt::rows::{Constraint, PathPoint};
use pvc_opt::{solve, Backend, Problem, SolveSettings};

const URDF: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/robots/irb140.urdf");
const Q_START: [f64; 6] = [-0.4, 0.4, 0.3, 0.0, std::f64::consts::FRAC_PI_2 - 0.7, 0.0];
const N: usize = 1000;

fn weld_problem() -> (Arc<CubicSpline>, Problem) {
    let model = Arc::new(RobotModel::from_urdf_file(URDF, &ToolFrame::link("tool0")).unwrap());
    let mut ws = model.workspace();
    model.set_configuration(&mut ws, &Q_START);
    let p = model.tool_position(&ws);
    let path = Arc::new(model.tool_line_path(&Q_START, [p.x, p.y + 0.4, p.z], 41).unwrap());
    let problem = Problem::new(path.clone())
        .with(TorqueLimits::from_urdf(model.clone()).unwrap())
        .with(urdf_velocity_limits(&model).unwrap())
        .with(ToolSpeedLimit::new(model, 0.1).unwrap());
    (path, problem)
}

fn rows(c: &mut Criterion) {
    let (path, problem) = weld_problem();
    let s: Vec<f64> = (0..=N).map(|k| k as f64 / N as f64).collect();
    let constraints: Vec<&dyn Constraint> = problem.constraints().iter().map(|c| &**c).collect();
    let per_node: usize = constraints.iter().map(|c| c.num_rows()).sum();
    let mut out = Vec::with_capacity(per_node * s.len());
    let (mut q, mut dq, mut ddq) = (vec![0.0; 6], vec![0.0; 6], vec![0.0; 6]);
    let mut group = c.benchmark_group("robot_rows");
    group.bench_function("nodes", |b| {
        b.iter(|| {
            out.clear();
            for &sk in &s {
                path.eval(sk, &mut q, &mut dq, &mut ddq);
                let point = PathPoint { s: sk, q: &q, dq: &dq, ddq: &ddq };
                constraints.iter().for_each(|c| c.rows(&point, &mut out));
            }
            black_box(out.len())
        })
    });
    group.bench_function("grid_rows", |b| b.iter(|| black_box(problem.grid_rows(&s))));
    group.finish();
}

fn rnea(c: &mut Criterion) {
    let model = RobotModel::from_urdf_file(URDF, &ToolFrame::link("tool0")).unwrap();
    let mut ws = model.workspace();
    let (q, qd, qdd) = ([0.3, -0.2, 0.5, 1.0, -0.7, 0.2], [0.5; 6], [-1.0; 6]);
    let (mut m, mut cc, mut g) = ([0.0; 6], [0.0; 6], [0.0; 6]);
    let mut group = c.benchmark_group("robot_rnea");
    group.bench_function("configuration", |b| b.iter(|| model.set_configuration(&mut ws, black_box(&q))));
    group.bench_function("rnea", |b| b.iter(|| model.rnea(&mut ws, black_box(&qd), black_box(&qdd), true, &mut m)));
    group.bench_function("path_torque_terms", |b| {
        b.iter(|| model.path_torque_terms(&mut ws, black_box(&qd), black_box(&qdd), &mut m, &mut cc, &mut g))
    });
    group.finish();
}

fn whole_solve(c: &mut Criterion) {
    let (_, problem) = weld_problem();
    let settings = SolveSettings { intervals: N, backend: Backend::Reachability, ..Default::default() };
    let mut group = c.benchmark_group("robot_solve");
    group.sample_size(20);
    group.bench_function("reachability", |b| b.iter(|| black_box(solve(&problem, &settings).unwrap().traversal_time)));
    group.finish();
}

criterion_group!(benches, rnea, rows, whole_solve);
criterion_main!(benches);
