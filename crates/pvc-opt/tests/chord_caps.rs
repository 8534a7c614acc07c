//! The velocity limits between the nodes, held by chord caps (`pvc_opt::chord`), against the
//! former interval cap on the 6-axis velocity + acceleration fixture at N = 100. Independent
//! of the crate's rows: the velocity limits are evaluated here from the path, `f'_j(s)² b(s) ≤
//! q̇max_j²`, at 100 points per interval of the answer's piecewise-linear `b`.

#[allow(dead_code)]
#[path = "../../../benches/lib.rs"]
mod fixtures;

use pvc_opt::chord::ChordCap;
use pvc_opt::reach;
use pvc_opt::rows::GridRows;
use pvc_opt::Problem;

/// The largest `b` the velocity limits admit at `s`, from the path.
fn bmax(problem: &Problem, qd_max: &[f64], s: f64) -> f64 {
    let n = qd_max.len();
    let (mut q, mut dq, mut ddq) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    problem.path().eval(s, &mut q, &mut dq, &mut ddq);
    dq.iter().zip(qd_max).map(|(d, v)| (v / d).powi(2)).fold(f64::INFINITY, f64::min)
}

/// The former discretisation: both nodes of interval `k` below the smallest `bmax` of its 11
/// samples, computed here from the path.
fn interval_cap_rows(problem: &Problem, qd_max: &[f64], g: &GridRows) -> GridRows {
    let n = g.intervals();
    let cap: Vec<f64> = (0..n)
        .map(|k| {
            let (a, b) = (g.s[k], g.s[k + 1]);
            (0..=10).map(|i| bmax(problem, qd_max, a + (b - a) * i as f64 / 10.0)).fold(f64::INFINITY, f64::min)
        })
        .collect();
    let mut old = g.clone();
    for k in 0..=n {
        let b = cap[k.saturating_sub(1)].min(cap[k.min(n - 1)]);
        old.chord_caps[k] = Some(ChordCap { b, interval: k.min(n - 1), cut: 0 });
    }
    old
}

/// Largest relative excess of `b` over `bmax` at `m` points per interval (`b` linear in `s`).
fn dense_velocity_violation(problem: &Problem, qd_max: &[f64], s: &[f64], b: &[f64], m: usize) -> f64 {
    let mut worst = 0.0f64;
    for k in 0..s.len() - 1 {
        for i in 1..m {
            let t = i as f64 / m as f64;
            let bk = b[k] + t * (b[k + 1] - b[k]);
            worst = worst.max(bk / bmax(problem, qd_max, s[k] + t * (s[k + 1] - s[k])) - 1.0);
        }
    }
    worst
}

#[test]
fn chord_caps_beat_the_interval_cap_and_hold_the_limits_between_the_nodes_at_n_100() {
    let problem = fixtures::limits_problem();
    let qd_max = fixtures::velocity_limits().qd_max;
    let n = 100;
    let s = pvc_opt::grid::uniform(0.0, 1.0, n);
    let g = problem.grid_rows(&s);
    let new = reach::solve(&g, 0.0, 0.0).expect("chord caps");
    let old = reach::solve(&interval_cap_rows(&problem, &qd_max, &g), 0.0, 0.0).expect("interval caps");
    // the velocity limits at the nodes only (what toppra and copp impose): a relaxation
    let mut relaxed = g.clone();
    relaxed.chord_caps.iter_mut().for_each(|c| *c = None);
    let relaxed = reach::solve(&relaxed, 0.0, 0.0).expect("nodes only");
    let dense = |b: &[f64]| dense_velocity_violation(&problem, &qd_max, &s, b, 100);
    let (dense_new, dense_relaxed) = (dense(&new.b), dense(&relaxed.b));
    println!(
        "T: chord caps {} (gap bound {:?}), interval cap {} ({:?}), nodes only {} ({:?}); dense velocity violation {dense_new:e}, nodes only {dense_relaxed:e}",
        new.time, new.optimality_gap_bound, old.time, old.optimality_gap_bound, relaxed.time, relaxed.optimality_gap_bound
    );
    // faster than the best profile the interval cap admits (the sweep's proven lower bound)
    let old_best = old.time - old.optimality_gap_bound.unwrap_or(0.0);
    assert!(new.time < old_best, "chord caps {} vs the interval cap's optimum ≥ {old_best}", new.time);
    // within 0.1 % of the relaxation that breaks the limits between the nodes (by 4e-3 here) …
    assert!(new.time <= relaxed.time * (1.0 + 1e-3), "chord caps {} vs nodes only {}", new.time, relaxed.time);
    assert!(dense_relaxed > 1e-3, "the fixture's velocity limits bind between the nodes: {dense_relaxed:e}");
    // … while holding them at 100 points per interval
    assert!(dense_new <= 1e-4, "velocity limits broken between the nodes by {dense_new:e}");
}

/// One joint, `f(s) = s + s²`: `bmax = 1/(1 + 2s)²` falls (convexly) over every interval, so
/// each node's chord cap lies below its own limit.
fn falling_limit_problem(sd0: f64) -> Problem {
    let path = pvc_opt::path::FnPath::new(
        1,
        (0.0, 1.0),
        |s, q| q[0] = s + s * s,
        |s, q| q[0] = 1.0 + 2.0 * s,
        |_, q| q[0] = 2.0,
    )
    .unwrap();
    Problem::new(std::sync::Arc::new(path))
        .with(pvc_opt::models::VelocityLimits::new(vec![1.0]).unwrap())
        .with(pvc_opt::models::AccelerationLimits::symmetric(vec![1.0]).unwrap())
        .boundary_speeds(sd0, 0.0)
}

#[test]
fn a_start_speed_above_the_chord_cap_is_located_at_the_joint_and_interval() {
    // ṡ0 = 1 meets q1's limit at s = 0 exactly, but not between the nodes of interval 0
    let s = pvc_opt::grid::uniform(0.0, 1.0, 4);
    let problem = falling_limit_problem(1.0);
    let g = problem.grid_rows(&s);
    let cap = g.chord_caps[0].expect("node 0 is capped by interval 0's cuts");
    assert!(cap.b < 1.0 && cap.interval == 0, "{cap:?}");
    match reach::solve(&g, 1.0, 0.0) {
        Err(reach::ReachError::Infeasible { index: 0, causes, .. }) => {
            let chord = causes.iter().find_map(|c| match c {
                reach::Binding::Chord { interval, s, label } => Some((*interval, *s, *label)),
                _ => None,
            });
            let (interval, at, label) = chord.unwrap_or_else(|| panic!("no chord cause in {causes:?}"));
            assert_eq!((interval, label.joint, label.kind), (0, 0, pvc_opt::rows::RowKind::Velocity));
            assert!(at > 0.0 && at < 0.25, "the binding sample lies inside interval 0: s = {at}");
        }
        other => panic!("{other:?}"),
    }
    let settings = pvc_opt::SolveSettings { intervals: 4, refinement: None, ..Default::default() };
    match pvc_opt::solve::solve_on_grid(&problem, &s, &settings) {
        Err(pvc_opt::SolveError::Infeasible { index: 0, label: Some(label), reason, .. }) => {
            assert_eq!(label.to_string(), "q1 velocity", "{reason}");
            assert!(reason.contains("start speed") && reason.contains("between the nodes"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    // just below the cap the start is admissible
    assert!(reach::solve(&g, cap.b * (1.0 - 1e-9), 0.0).is_ok());
}
