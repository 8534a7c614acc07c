//! The reachability backend against references that need no other backend: closed forms
//! (bang-bang on a line, pure velocity limit, trapezoid, the thesis's 2-axis example without
//! damping), an LP per node (Clarabel) for "no `b_k` can be raised", a small SOCP (Clarabel)
//! for the optimum where greedy is not exact, and the rows themselves re-evaluated at every
//! collocation point. Paths and constraints are written here, in closed form, so that these
//! tests depend on nothing but `rows` and `reach`.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SecondOrderConeT, SolverStatus, SupportedConeT,
    ZeroConeT,
};
use pvc_core::path::PathEval;
use pvc_opt::reach::{self, Binding, Bound, ReachError, ReachSolution, FEAS_TOL};
use pvc_opt::rows::{Constraint, GridRows, PathPoint, Row, RowKind, RowLabel};

// ---------- paths and constraints in closed form ----------

/// `q_i(s) = Σ_j coef[i][j] s^j`, `s ∈ [0, 1]`.
struct Poly {
    coef: Vec<Vec<f64>>,
}

impl PathEval for Poly {
    fn dof(&self) -> usize {
        self.coef.len()
    }
    fn s_range(&self) -> (f64, f64) {
        (0.0, 1.0)
    }
    fn eval(&self, s: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]) {
        let s = s.clamp(0.0, 1.0);
        for (i, c) in self.coef.iter().enumerate() {
            let (mut v, mut d, mut dd) = (0.0, 0.0, 0.0);
            for (j, &cj) in c.iter().enumerate() {
                let j = j as i32;
                v += cj * s.powi(j);
                if j >= 1 {
                    d += cj * j as f64 * s.powi(j - 1);
                }
                if j >= 2 {
                    dd += cj * (j * (j - 1)) as f64 * s.powi(j - 2);
                }
            }
            (q[i], dq[i], ddq[i]) = (v, d, dd);
        }
    }
}

fn line(dir: &[f64]) -> Poly {
    Poly { coef: dir.iter().map(|&d| vec![0.0, d]).collect() }
}

/// `|q̇_i| ≤ v_i`: the row `f'_i² b ≤ v_i²`.
struct Vel(Vec<f64>);
impl Constraint for Vel {
    fn num_rows(&self) -> usize {
        self.0.len()
    }
    fn rows(&self, p: &PathPoint<'_>, out: &mut Vec<Row>) {
        for (j, &v) in self.0.iter().enumerate() {
            let label = RowLabel { kind: RowKind::Velocity, joint: j };
            out.push(Row { m: 0.0, c: p.dq[j] * p.dq[j], d: 0.0, g: 0.0, lo: f64::NEG_INFINITY, hi: v * v, label });
        }
    }
}

/// `|q̈_i| ≤ A_i`, `q̈ = f' a + f'' b`.
struct Acc(Vec<f64>);
impl Constraint for Acc {
    fn num_rows(&self) -> usize {
        self.0.len()
    }
    fn rows(&self, p: &PathPoint<'_>, out: &mut Vec<Row>) {
        for (j, &a) in self.0.iter().enumerate() {
            let label = RowLabel { kind: RowKind::Acceleration, joint: j };
            out.push(Row { m: p.dq[j], c: p.ddq[j], d: 0.0, g: 0.0, lo: -a, hi: a, label });
        }
    }
}

/// `|M_i q̈_i + g_i| ≤ τ_i` with constant diagonal `M` and constant load `g`.
struct Torque {
    mass: Vec<f64>,
    load: Vec<f64>,
    tau: Vec<f64>,
}
impl Constraint for Torque {
    fn num_rows(&self) -> usize {
        self.mass.len()
    }
    fn rows(&self, p: &PathPoint<'_>, out: &mut Vec<Row>) {
        for j in 0..self.mass.len() {
            let label = RowLabel { kind: RowKind::Input, joint: j };
            let m = self.mass[j];
            out.push(Row {
                m: m * p.dq[j],
                c: m * p.ddq[j],
                d: 0.0,
                g: self.load[j],
                lo: -self.tau[j],
                hi: self.tau[j],
                label,
            });
        }
    }
}

fn uniform(n: usize) -> Vec<f64> {
    (0..=n).map(|k| k as f64 / n as f64).collect()
}

fn rows(path: &(dyn PathEval + Sync), cs: &[&dyn Constraint], n: usize) -> GridRows {
    GridRows::build(path, cs, &uniform(n))
}

// ---------- independent checks ----------

/// Largest relative violation of every row at both ends of every interval, the chord cuts and
/// caps and
/// `b ≥ 0`, evaluated here from the rows (not from the backend's own check).
fn violation(g: &GridRows, b: &[f64]) -> f64 {
    let mut worst = 0.0f64;
    for k in 0..g.intervals() {
        let a = (b[k + 1] - b[k]) / (2.0 * (g.s[k + 1] - g.s[k]));
        for node in [k, k + 1] {
            for r in g.node(node) {
                worst = worst.max(r.relative_violation(a, b[node]));
            }
            worst = worst.max(-b[node]);
            if let Some(c) = g.chord_caps[node] {
                worst = worst.max((b[node] - c.b) / c.b.abs().max(1e-300));
            }
        }
        for c in g.chords(k) {
            worst = worst.max((c.value(b[k], b[k + 1]) - c.rhs) / c.rhs.abs().max(1e-300));
        }
    }
    worst
}

fn time(s: &[f64], b: &[f64]) -> f64 {
    (0..s.len() - 1).map(|k| 2.0 * (s[k + 1] - s[k]) / (b[k].sqrt() + b[k + 1].sqrt())).sum()
}

fn solve_ok(g: &GridRows, b0: f64, bn: f64) -> ReachSolution {
    let sol = reach::solve(g, b0, bn).expect("feasible problem");
    assert!(violation(g, &sol.b) <= FEAS_TOL, "violation {}", violation(g, &sol.b));
    assert!((time(&g.s, &sol.b) - sol.time).abs() <= 1e-12 * sol.time);
    assert_eq!((sol.b[0], sol.b[g.intervals()]), (b0, bn));
    sol
}

/// The linear constraints of the discrete problem as `A x ≤ h` over `x = b_0..b_N`
/// (rows at both ends of every interval, chord caps, `b ≥ 0`) plus the two boundary equalities.
fn lp_model(g: &GridRows, b0: f64, bn: f64) -> (Vec<Vec<f64>>, Vec<f64>, usize) {
    let n = g.intervals();
    let mut a = vec![];
    let mut h = vec![];
    let mut e0 = vec![0.0; n + 1];
    e0[0] = 1.0;
    let mut en = vec![0.0; n + 1];
    en[n] = 1.0;
    a.extend([e0, en]);
    h.extend([b0, bn]);
    for k in 0..n {
        let hk = 1.0 / (2.0 * (g.s[k + 1] - g.s[k]));
        for node in [k, k + 1] {
            for r in g.node(node) {
                let mut row = vec![0.0; n + 1];
                row[k] -= r.m * hk;
                row[k + 1] += r.m * hk;
                row[node] += r.c;
                if r.hi.is_finite() {
                    a.push(row.clone());
                    h.push(r.hi - r.g);
                }
                if r.lo.is_finite() {
                    a.push(row.iter().map(|v| -v).collect());
                    h.push(r.g - r.lo);
                }
            }
        }
    }
    for (k, cap) in g.chord_caps.iter().enumerate() {
        if let Some(c) = cap {
            let mut row = vec![0.0; n + 1];
            row[k] = 1.0;
            a.push(row);
            h.push(c.b);
        }
    }
    for k in 0..=n {
        let mut row = vec![0.0; n + 1];
        row[k] = -1.0;
        a.push(row);
        h.push(0.0);
    }
    (a, h, 2)
}

fn settings() -> clarabel::solver::DefaultSettings<f64> {
    DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(1e-11)
        .tol_gap_rel(1e-11)
        .tol_feas(1e-11)
        .build()
        .unwrap()
}

/// `max b_j` over the discrete problem, by Clarabel: the envelope no feasible profile exceeds.
fn lp_max_b(g: &GridRows, b0: f64, bn: f64, j: usize) -> f64 {
    let (a, h, eq) = lp_model(g, b0, bn);
    let nv = g.s.len();
    let mut q = vec![0.0; nv];
    q[j] = -1.0;
    let p = CscMatrix::zeros((nv, nv));
    let cones: [SupportedConeT<f64>; 2] = [ZeroConeT(eq), NonnegativeConeT(a.len() - eq)];
    let mut s = DefaultSolver::new(&p, &q, &CscMatrix::from(&a), &h, &cones, settings()).unwrap();
    s.solve();
    assert_eq!(s.solution.status, SolverStatus::Solved);
    s.solution.x[j]
}

/// Minimum `T` of the discrete problem by Clarabel (Verscheure's SOCP, written densely for
/// tiny grids): variables `b (N+1), c (N+1), e (N)`, `c_k² ≤ b_k`, `e_k (c_k + c_{k+1}) ≥ 1`.
fn socp_time(g: &GridRows, b0: f64, bn: f64) -> f64 {
    let n = g.intervals();
    let (lin, h_lin, eq) = lp_model(g, b0, bn);
    let nv = (n + 1) + (n + 1) + n;
    let (ci, ei) = (|k: usize| n + 1 + k, |k: usize| 2 * (n + 1) + k);
    let mut a: Vec<Vec<f64>> = lin
        .into_iter()
        .map(|mut r| {
            r.resize(nv, 0.0);
            r
        })
        .collect();
    let mut h = h_lin;
    let mut cones: Vec<SupportedConeT<f64>> = vec![ZeroConeT(eq), NonnegativeConeT(a.len() - eq)];
    // c_k² ≤ b_k  ⇔  ‖(b_k − 1, 2 c_k)‖ ≤ b_k + 1; cone rows s = h − A x
    for k in 0..=n {
        let mut r0 = vec![0.0; nv];
        r0[k] = -1.0;
        let mut r1 = vec![0.0; nv];
        r1[k] = -1.0;
        let mut r2 = vec![0.0; nv];
        r2[ci(k)] = -2.0;
        a.extend([r0, r1, r2]);
        h.extend([1.0, -1.0, 0.0]);
        cones.push(SecondOrderConeT(3));
    }
    // e (c_k + c_{k+1}) ≥ 1  ⇔  ‖(e − w, 2)‖ ≤ e + w with w = c_k + c_{k+1}
    for k in 0..n {
        let mut r0 = vec![0.0; nv];
        r0[ei(k)] = -1.0;
        r0[ci(k)] = -1.0;
        r0[ci(k + 1)] = -1.0;
        let mut r1 = vec![0.0; nv];
        r1[ei(k)] = -1.0;
        r1[ci(k)] = 1.0;
        r1[ci(k + 1)] = 1.0;
        a.extend([r0, r1, vec![0.0; nv]]);
        h.extend([0.0, 0.0, 2.0]);
        cones.push(SecondOrderConeT(3));
    }
    let mut q = vec![0.0; nv];
    for k in 0..n {
        q[ei(k)] = 2.0 * (g.s[k + 1] - g.s[k]);
    }
    let p = CscMatrix::zeros((nv, nv));
    let st = DefaultSettingsBuilder::default().verbose(false).build().unwrap();
    let mut s = DefaultSolver::new(&p, &q, &CscMatrix::from(&a), &h, &cones, st).unwrap();
    s.solve();
    assert!(matches!(s.solution.status, SolverStatus::Solved | SolverStatus::AlmostSolved), "{:?}", s.solution.status);
    // T of the solver's b (its objective value credits c_k slightly above √b_k within its
    // tolerance, which matters where b ≈ 0 at rest)
    let mut b: Vec<f64> = s.solution.x[..=n].iter().map(|v| v.max(0.0)).collect();
    (b[0], b[n]) = (b0, bn);
    time(&g.s, &b)
}

/// A seeded xorshift generator for the randomised tests.
struct Rand(u64);
impl Rand {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

fn random_poly(rng: &mut Rand, dof: usize, degree: usize) -> Poly {
    Poly { coef: (0..dof).map(|_| (0..=degree).map(|_| rng.uniform(-2.0, 2.0)).collect()).collect() }
}

// ---------- closed forms ----------

#[test]
fn bang_bang_on_a_line_takes_two_root_l_over_a() {
    // q = 3 s, |q̈| ≤ 2: s̈ ≤ 2/3, rest to rest over s ∈ [0, 1]: T = 2 √(1 / (2/3)); exact on
    // the grid when the switch s = 1/2 is a node
    let (path, acc) = (line(&[3.0]), Acc(vec![2.0]));
    for n in [2, 10, 1000] {
        let sol = solve_ok(&rows(&path, &[&acc], n), 0.0, 0.0);
        let exact = 2.0 * (1.5f64).sqrt();
        assert!((sol.time - exact).abs() < 1e-12 * exact, "N = {n}: {} vs {exact}", sol.time);
        assert_eq!(sol.optimality_gap_bound, None);
    }
}

#[test]
fn pure_velocity_limit_gives_length_over_speed() {
    // q = [2, −1] s, |q̇| ≤ [1, 2] → ṡ ≤ 1/2: at speed already, T = 1 / (1/2) = 2
    let (path, vel) = (line(&[2.0, -1.0]), Vel(vec![1.0, 2.0]));
    let g = rows(&path, &[&vel], 50);
    let sol = solve_ok(&g, 0.25, 0.25);
    assert!((sol.time - 2.0).abs() < 1e-13, "{}", sol.time);
    // from and to rest with unbounded acceleration the first and last intervals are ramps:
    // T = (N − 2)Δs/v + 2·2Δs/v = (1 + 2/N) L/v
    let sol = solve_ok(&g, 0.0, 0.0);
    assert!((sol.time - 2.0 * (1.0 + 2.0 / 50.0)).abs() < 1e-12, "{}", sol.time);
}

#[test]
fn velocity_and_acceleration_limits_give_the_trapezoid_time() {
    // q = s, |q̇| ≤ 1/2, |q̈| ≤ 1: T = L/V + V/A = 2.5; switches at s = 1/8, 7/8 are nodes
    let (path, vel, acc) = (line(&[1.0]), Vel(vec![0.5]), Acc(vec![1.0]));
    for n in [8, 64, 800] {
        let sol = solve_ok(&rows(&path, &[&vel, &acc], n), 0.0, 0.0);
        assert!((sol.time - 2.5).abs() < 1e-12, "N = {n}: {}", sol.time);
    }
}

#[test]
fn thesis_two_axis_example_without_damping_takes_four_seconds() {
    // eq. 2.8–2.11 with D = 0: M = diag(1, 1.5), f = [4, 1] s, |τ| ≤ 1: joint 1 binds,
    // s̈ ≤ 1/4, T = 2 √(1 / (1/4)) = 4 s
    let path = line(&[4.0, 1.0]);
    let torque = Torque { mass: vec![1.0, 1.5], load: vec![0.0, 0.0], tau: vec![1.0, 1.0] };
    for n in [100, 1000, 10000] {
        let sol = solve_ok(&rows(&path, &[&torque], n), 0.0, 0.0);
        // b_{k+1} follows from b_k by one rounded division per step: up to ~N ulps accumulate
        let tol = 4.0 * f64::EPSILON * n as f64;
        assert!((sol.time - 4.0).abs() < tol * 4.0, "N = {n}: {}", sol.time);
        assert_eq!(sol.optimality_gap_bound, None);
    }
}

// ---------- optimality against Clarabel ----------

#[test]
fn certified_profiles_are_the_largest_feasible_b_at_every_node() {
    // a path where no joint reverses on the grid: greedy is exact, so b_k = max b_k over the
    // whole feasible polytope (an LP per node); the envelope is an upper bound everywhere
    let path = Poly { coef: vec![vec![0.0, 1.0, 0.8, -0.3], vec![0.0, -0.5, 0.2, 0.4]] };
    let (vel, acc) = (Vel(vec![1.0, 0.8]), Acc(vec![2.0, 1.5]));
    let g = rows(&path, &[&vel, &acc], 12);
    let sol = solve_ok(&g, 0.0, 0.0);
    assert_eq!(sol.optimality_gap_bound, None);
    for j in 1..12 {
        let best = lp_max_b(&g, 0.0, 0.0, j);
        assert!((sol.b[j] - best).abs() <= 1e-8 * best, "node {j}: {} vs LP {best}", sol.b[j]);
    }
}

#[test]
fn envelope_bounds_every_feasible_profile_and_gap_bounds_the_optimum() {
    // random cubic paths with reversals on coarse grids: wherever greedy is not certified,
    // the optimum (SOCP) lies in [time − gap, time]; the envelope is above the LP max b_j.
    // Boundary speeds b = 0.01 rather than rest: at rest the SOCP's T is only ~1e-6 accurate
    // (T is steep in √b near b = 0), here it is ~1e-9.
    let (b0, bn) = (0.01, 0.01);
    let mut rng = Rand(0x9e37_79b9_7f4a_7c15);
    let (mut uncertified, mut solved) = (0, 0);
    for case in 0..40 {
        let path = random_poly(&mut rng, 2, 3);
        let vel = Vel((0..2).map(|_| rng.uniform(0.5, 2.0)).collect());
        let acc = Acc((0..2).map(|_| rng.uniform(0.5, 3.0)).collect());
        let g = rows(&path, &[&vel, &acc], 8);
        if matches!(reach::solve(&g, b0, bn), Err(ReachError::Infeasible { .. })) {
            continue; // b0 or bn above a velocity limit
        }
        solved += 1;
        let sol = solve_ok(&g, b0, bn);
        let opt = socp_time(&g, b0, bn);
        let gap = sol.optimality_gap_bound.unwrap_or(0.0);
        assert!(sol.time >= opt - 1e-7 * opt, "case {case}: greedy {} below optimum {opt}", sol.time);
        assert!(sol.time - gap <= opt + 1e-7 * opt, "case {case}: lower bound {} above optimum {opt}", sol.time - gap);
        if sol.optimality_gap_bound.is_none() {
            assert!((sol.time - opt).abs() <= 1e-7 * opt, "case {case}: certified {} vs {opt}", sol.time);
        } else {
            uncertified += 1;
        }
        let j = 1 + case % 7;
        let best = lp_max_b(&g, b0, bn, j);
        assert!(sol.envelope[j] >= best * (1.0 - 1e-8), "case {case}: envelope {} below LP {best}", sol.envelope[j]);
    }
    assert!(solved >= 30 && uncertified > 0, "{solved} solved, {uncertified} of them not certified");
}

#[test]
fn random_paths_satisfy_every_row_at_every_collocation_point() {
    let mut rng = Rand(42);
    for _ in 0..30 {
        let dof = 1 + (rng.uniform(0.0, 6.0) as usize);
        let path = random_poly(&mut rng, dof, 5);
        let vel = Vel((0..dof).map(|_| rng.uniform(0.3, 3.0)).collect());
        let acc = Acc((0..dof).map(|_| rng.uniform(0.3, 5.0)).collect());
        let n = 20 + (rng.uniform(0.0, 400.0) as usize);
        let g = rows(&path, &[&vel, &acc], n);
        let sol = solve_ok(&g, 0.0, 0.0);
        assert!(sol.time_lower_bound <= sol.time);
        assert!(sol.b.iter().zip(&sol.envelope).all(|(b, u)| b <= u));
        for (k, (b, c)) in sol.b.iter().zip(&sol.controllable).enumerate() {
            assert!(*b >= c[0] * (1.0 - 1e-12) && *b <= c[1] * (1.0 + 1e-12), "node {k}/{n}: b = {b} outside {c:?}");
        }
    }
}

#[test]
fn refining_the_grid_shrinks_the_gap_bound() {
    let mut rng = Rand(7);
    let path = random_poly(&mut rng, 3, 4);
    let (vel, acc) = (Vel(vec![1.0; 3]), Acc(vec![2.0; 3]));
    let gap = |n| {
        let s = solve_ok(&rows(&path, &[&vel, &acc], n), 0.0, 0.0);
        s.optimality_gap_bound.unwrap_or(0.0) / s.time
    };
    let (g100, g1000) = (gap(100), gap(1000));
    assert!(g1000 <= g100 && g1000 < 1e-6, "relative gap bound {g100} at N = 100, {g1000} at N = 1000");
}

// ---------- errors ----------

#[test]
fn a_load_beyond_the_torque_limit_is_located_by_node_and_joint() {
    // joint 1 does not move and carries |g| = 1.2 > τ = 1 for s > 0.5 (a load picked up
    // half-way): no speed helps, the first node with s > 0.5 is infeasible
    struct Load;
    impl Constraint for Load {
        fn num_rows(&self) -> usize {
            1
        }
        fn rows(&self, p: &PathPoint<'_>, out: &mut Vec<Row>) {
            let g = if p.s > 0.5 { 1.2 } else { 0.0 };
            let label = RowLabel { kind: RowKind::Input, joint: 1 };
            out.push(Row { m: p.dq[1], c: p.ddq[1], d: 0.0, g, lo: -1.0, hi: 1.0, label });
        }
    }
    let g = rows(&line(&[1.0, 0.0]), &[&Load, &Acc(vec![1.0, 1.0])], 10);
    match reach::solve(&g, 0.0, 0.0) {
        Err(ReachError::Infeasible { index, s, causes }) => {
            assert_eq!(index, 6, "{causes:?}");
            assert!((s - 0.6).abs() < 1e-12);
            let joint1 = RowLabel { kind: RowKind::Input, joint: 1 };
            assert!(
                causes.iter().any(|c| matches!(c, Binding::Row { label, bound: Bound::Upper, .. } if *label == joint1)),
                "{causes:?}"
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_moving_joint_under_load_decelerates_instead() {
    // the same load on a moving joint (m = 1) is feasible: −1 ≤ a + 1.2 ≤ 1 asks a ≤ −0.2
    struct Load;
    impl Constraint for Load {
        fn num_rows(&self) -> usize {
            1
        }
        fn rows(&self, p: &PathPoint<'_>, out: &mut Vec<Row>) {
            let g = if p.s > 0.5 { 1.2 } else { 0.0 };
            let label = RowLabel { kind: RowKind::Input, joint: 0 };
            out.push(Row { m: p.dq[0], c: 0.0, d: 0.0, g, lo: -1.0, hi: 1.0, label });
        }
    }
    let sol = solve_ok(&rows(&line(&[1.0]), &[&Load], 10), 0.0, 0.0);
    assert!(sol.a[6..].iter().all(|&a| a <= -0.2 + 1e-12), "{:?}", sol.a);
}

#[test]
fn a_start_speed_above_the_velocity_limit_is_located_at_node_zero() {
    let g = rows(&line(&[1.0]), &[&Vel(vec![1.0]), &Acc(vec![1.0])], 10);
    match reach::solve(&g, 4.0, 0.0) {
        Err(ReachError::Infeasible { index: 0, causes, .. }) => {
            assert!(
                causes.iter().any(|c| matches!(c, Binding::Row { label, .. } if label.kind == RowKind::Velocity)),
                "{causes:?}"
            );
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn incompatible_boundary_speeds_are_reported() {
    // |s̈| ≤ 1 over s ∈ [0, 1] cannot take b from 0 to 9 (needs b ≤ 2)
    let g = rows(&line(&[1.0]), &[&Acc(vec![1.0])], 10);
    assert!(matches!(
        reach::solve(&g, 0.0, 9.0),
        Err(ReachError::Infeasible { .. } | ReachError::StartNotControllable { .. })
    ));
    let sol = solve_ok(&g, 0.0, 2.0); // exactly reachable: full acceleration all the way
    assert!((sol.time - 2f64.sqrt()).abs() < 1e-12);
}

#[test]
fn velocity_linear_terms_and_bad_input_are_refused() {
    let mut g = rows(&line(&[1.0]), &[&Acc(vec![1.0])], 4);
    assert!(matches!(reach::solve(&g, -1.0, 0.0), Err(ReachError::BadBoundary { which: "b0", .. })));
    assert!(matches!(reach::solve(&g, 0.0, f64::NAN), Err(ReachError::BadBoundary { which: "bn", .. })));
    // a velocity-linear term needs an acceleration term in its row (the sweep takes d·√b
    // with m ≠ 0: tests/reach_sqrt.rs)
    let m3 = g.rows[3].m;
    (g.rows[3].m, g.rows[3].d) = (0.0, 0.1);
    assert!(matches!(reach::solve(&g, 0.0, 0.0), Err(ReachError::SqrtTerm { index: 3, .. })));
    (g.rows[3].m, g.rows[3].d) = (m3, 0.0);
    g.rows[2].m = f64::NAN;
    assert!(matches!(reach::solve(&g, 0.0, 0.0), Err(ReachError::BadRow { index: 2, .. })));
    g.rows[2].m = 1.0;
    g.s[2] = g.s[1];
    assert!(matches!(reach::solve(&g, 0.0, 0.0), Err(ReachError::BadGrid { index: 2, .. })));
    g.s[2] = 0.5;
    g.chord_caps.pop();
    assert!(matches!(reach::solve(&g, 0.0, 0.0), Err(ReachError::Shape { what: "chord_caps", .. })));
}

#[test]
fn unlimited_speed_is_reported_as_unbounded() {
    // an acceleration limit on joint 0 only, joint 0 not moving: nothing limits s
    let g = rows(&line(&[0.0, 1.0]), &[&Acc(vec![1.0])], 4);
    assert!(
        matches!(reach::solve(&g, 0.0, 0.0), Err(ReachError::Unbounded { .. })),
        "{:?}",
        reach::solve(&g, 0.0, 0.0)
    );
}

#[test]
fn rest_to_rest_over_one_interval_is_no_motion() {
    // b_0 = b_1 = 0 is the only profile: it never moves, T = ∞
    let g = rows(&line(&[1.0]), &[&Acc(vec![1.0])], 1);
    assert_eq!(reach::solve(&g, 0.0, 0.0).unwrap_err(), ReachError::NoMotion { index: 0, s: 0.0 });
    assert!((solve_ok(&g, 0.0, 2.0).time - 2f64.sqrt()).abs() < 1e-12); // full acceleration
}

#[test]
fn no_constraint_at_all_is_unbounded() {
    let g = rows(&line(&[1.0]), &[], 3);
    assert!(matches!(reach::solve(&g, 0.0, 0.0), Err(ReachError::Unbounded { .. })));
}
