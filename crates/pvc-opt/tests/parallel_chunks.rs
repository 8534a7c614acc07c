//! The loops over a grid's intervals run in chunks on the cores (pvc-opt's `parallel`
//! module): every interval must come out as it does when it is the whole grid, whatever
//! thread computed it.
//! On a 1000-interval grid (two threads wherever two cores are free), compared to the last
//! bit: each interval's chord cuts, node caps, dense check and a-priori estimate against the
//! interval built alone (the grid of its two nodes).

#[allow(dead_code)]
#[path = "../../../benches/lib.rs"]
mod fixtures;

use pvc_opt::{grid, path_grid, solve_on_grid, SolveSettings};

const N: usize = 1000;

#[test]
fn every_interval_of_a_grid_built_in_chunks_is_the_interval_built_alone() {
    let problem = fixtures::limits_problem();
    let s = grid::uniform(0.0, 1.0, N);
    let alone = |k: usize| &s[k..=k + 1];

    let rows = problem.grid_rows(&s);
    let ones: Vec<_> = (0..N).map(|k| problem.grid_rows(alone(k))).collect();
    for (k, one) in ones.iter().enumerate() {
        assert_eq!(rows.node(k), one.node(0), "node {k}");
        assert_eq!(rows.chords(k), one.chords(0), "chord cuts of interval {k}");
    }
    // a node's cap is the tighter of its two intervals' caps
    let cap = |one: &pvc_opt::rows::GridRows, node: usize| one.chord_caps[node].map(|c| c.b);
    for k in 0..=N {
        let sides = [k.checked_sub(1).map(|i| cap(&ones[i], 1)), ones.get(k).map(|one| cap(one, 0))];
        let expected = sides.into_iter().flatten().flatten().reduce(f64::min);
        assert_eq!(rows.chord_caps[k].map(|c| c.b), expected, "cap of node {k}");
    }
    assert!(rows.chord_caps.iter().any(Option::is_some), "the fixture's velocity limits bind between nodes");

    let settings = SolveSettings { refinement: None, error_estimate: false, ..SolveSettings::default() };
    let sol = solve_on_grid(&problem, &s, &settings).expect("the fixture solves");
    let dense = grid::interval_violations(&problem, &s, &sol.b, &sol.a, 10);
    let estimate = path_grid::estimated_violations(&problem, &s);
    assert!(dense.iter().any(|&v| v > 0.0), "the dense check finds something to compare");
    for k in 0..N {
        let one = grid::interval_violations(&problem, alone(k), &sol.b[k..=k + 1], &sol.a[k..=k], 10);
        assert_eq!(dense[k], one[0], "dense check of interval {k}");
        assert_eq!(estimate[k], path_grid::estimated_violations(&problem, alone(k))[0], "estimate of interval {k}");
    }
}

#[test]
fn solves_on_several_threads_at_once_give_the_answer_of_one() {
    // each solve counts its thread and takes helpers only where cores are free: whichever
    // it gets, the answer is the same
    let problem = fixtures::limits_problem();
    let settings = SolveSettings::default();
    let alone = pvc_opt::solve(&problem, &settings).expect("the fixture solves");
    let at_once: Vec<_> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..3).map(|_| scope.spawn(|| pvc_opt::solve(&problem, &settings))).collect();
        handles.into_iter().map(|h| h.join().expect("no panic").expect("the fixture solves")).collect()
    });
    for sol in at_once {
        assert_eq!((&sol.s, &sol.b), (&alone.s, &alone.b));
        assert_eq!(sol.t_error_estimate, alone.t_error_estimate);
        assert_eq!(sol.check.dense_max, alone.check.dense_max);
    }
}
