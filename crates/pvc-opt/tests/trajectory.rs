//! Time-domain trajectories (`pvc_opt::trajectory`): the time law against closed forms, the
//! sampled joint values against finite differences and the chain rule, bad input as errors;
//! second-order laws (`s̈` linear in `s` on each interval) against quadrature, a closed form
//! and an RK4 integration of `s̈ = a(s)`.

mod quadrature;

use pvc_core::path::PathEval;
use pvc_opt::rows::{Constraint, PathPoint, Row, RowKind, RowLabel};
use pvc_opt::trajectory::{sample_law, sample_profile, sample_times, TimeLaw, TrajectoryError, MAX_SAMPLES};

/// `f_j(s) = A_j sin(w_j s) + c_j s` on `[0, 1]`: smooth, with closed-form derivatives.
struct SinePath {
    amp: Vec<f64>,
    freq: Vec<f64>,
    slope: Vec<f64>,
}

impl SinePath {
    fn two_axis() -> Self {
        Self { amp: vec![0.3, -0.2], freq: vec![3.0, 5.0], slope: vec![1.0, 0.5] }
    }
}

impl PathEval for SinePath {
    fn dof(&self) -> usize {
        self.amp.len()
    }
    fn s_range(&self) -> (f64, f64) {
        (0.0, 1.0)
    }
    fn eval(&self, s: f64, q: &mut [f64], dq: &mut [f64], ddq: &mut [f64]) {
        let s = s.clamp(0.0, 1.0);
        for j in 0..self.dof() {
            let (a, w, c) = (self.amp[j], self.freq[j], self.slope[j]);
            q[j] = a * (w * s).sin() + c * s;
            dq[j] = a * w * (w * s).cos() + c;
            ddq[j] = -a * w * w * (w * s).sin();
        }
    }
}

/// Linear dynamics `τ = M q̈ + D q̇` (diagonal) as input rows: `m = M f'`, `c = M f''`,
/// `d = D f'` (thesis eq. 2.14–2.15).
struct DiagonalDynamics {
    mass: Vec<f64>,
    damping: Vec<f64>,
}

impl Constraint for DiagonalDynamics {
    fn num_rows(&self) -> usize {
        self.mass.len()
    }
    fn rows(&self, p: &PathPoint<'_>, out: &mut Vec<Row>) {
        for j in 0..self.mass.len() {
            out.push(Row {
                m: self.mass[j] * p.dq[j],
                c: self.mass[j] * p.ddq[j],
                d: self.damping[j] * p.dq[j],
                g: 0.0,
                lo: -1.0,
                hi: 1.0,
                label: RowLabel { kind: RowKind::Input, joint: j },
            });
        }
    }
}

fn uniform_grid(n: usize) -> Vec<f64> {
    (0..=n).map(|k| k as f64 / n as f64).collect()
}

/// A rest-to-rest profile `b(s) = 4 s (1 − s)` sampled on the grid (linear between nodes).
fn parabola_profile(n: usize) -> (Vec<f64>, Vec<f64>) {
    let s = uniform_grid(n);
    let b = s.iter().map(|&x| 4.0 * x * (1.0 - x)).collect();
    (s, b)
}

#[test]
fn constant_acceleration_from_rest_reproduces_the_closed_form() {
    // one interval, b: 0 → 4 over Δs = 1, so a = 2, s(t) = t², ṡ = 2t, T = 1
    let law = TimeLaw::new(&[0.0, 1.0], &[0.0, 4.0]).unwrap();
    assert!((law.traversal_time() - 1.0).abs() < 1e-15);
    assert!((law.interval_accelerations()[0] - 2.0).abs() < 1e-15);
    for i in 0..=20 {
        let t = i as f64 / 20.0;
        let st = law.at(t, 0);
        assert!((st.s - t * t).abs() < 1e-14, "s({t}) = {}", st.s);
        assert!((st.sd - 2.0 * t).abs() < 1e-14);
        assert_eq!(st.sdd, 2.0);
    }
}

#[test]
fn decelerating_interval_to_rest_reproduces_the_closed_form() {
    // b: 9 → 0 over Δs = 1.5: a = −3, ṡ = 3 − 3t, s = 3t − 1.5t², T = 1
    let law = TimeLaw::new(&[0.5, 2.0], &[9.0, 0.0]).unwrap();
    assert!((law.traversal_time() - 1.0).abs() < 1e-15);
    for i in 0..=10 {
        let t = i as f64 / 10.0;
        let st = law.at(t, 0);
        assert!((st.s - (0.5 + 3.0 * t - 1.5 * t * t)).abs() < 1e-14);
        assert!((st.sd - (3.0 - 3.0 * t)).abs() < 1e-14);
    }
}

#[test]
fn constant_speed_intervals_move_linearly_in_time() {
    // a_k = 0 exactly: no division by a anywhere
    let s = [0.0, 0.2, 0.7, 1.0];
    let law = TimeLaw::new(&s, &[0.25; 4]).unwrap();
    assert!((law.traversal_time() - 2.0).abs() < 1e-14);
    for i in 0..=40 {
        let t = i as f64 * 0.05;
        let st = law.at(t, 0);
        assert!((st.s - 0.5 * t).abs() < 1e-14);
        assert!((st.sd - 0.5).abs() < 1e-15);
        assert_eq!(st.sdd, 0.0);
    }
}

#[test]
fn node_times_are_the_sum_of_interval_durations_and_hit_the_nodes() {
    let (s, b) = parabola_profile(50);
    let law = TimeLaw::new(&s, &b).unwrap();
    let mut t = 0.0;
    for k in 0..50 {
        assert!((law.node_times()[k] - t).abs() < 1e-12);
        let st = law.at(t, 0);
        assert!((st.s - s[k]).abs() < 1e-12, "node {k}");
        assert!((st.sd - b[k].sqrt()).abs() < 1e-9, "node {k}");
        t += 2.0 * (s[k + 1] - s[k]) / (b[k].sqrt() + b[k + 1].sqrt());
    }
    assert!((law.traversal_time() - t).abs() < 1e-12);
}

#[test]
fn last_sample_is_the_traversal_time_and_the_rest_are_uniform() {
    let (s, b) = parabola_profile(40);
    let path = SinePath::two_axis();
    let traj = sample_profile(&path, &[], &s, &b, 0.01).unwrap();
    let t_end = TimeLaw::new(&s, &b).unwrap().traversal_time();
    let n = traj.len();
    assert_eq!(traj.t[n - 1], t_end);
    assert_eq!(traj.traversal_time, t_end);
    assert!(t_end - traj.t[n - 2] <= 0.01 && t_end - traj.t[n - 2] > 0.0);
    for i in 0..n - 1 {
        assert!((traj.t[i] - i as f64 * 0.01).abs() < 1e-12);
    }
    assert_eq!(traj.s[n - 1], 1.0);
    assert_eq!(traj.sd[n - 1], 0.0);
}

#[test]
fn sample_times_end_on_t_when_t_is_a_multiple_of_dt() {
    let t = sample_times(1.0, 0.25).unwrap();
    assert_eq!(t, vec![0.0, 0.25, 0.5, 0.75, 1.0]);
    let t = sample_times(0.1, 1.0).unwrap();
    assert_eq!(t, vec![0.0, 0.1]);
}

#[test]
fn path_parameter_is_monotone_and_stays_on_the_grid_range() {
    let (s, b) = parabola_profile(200);
    let traj = sample_profile(&SinePath::two_axis(), &[], &s, &b, 0.003).unwrap();
    assert_eq!(traj.s[0], 0.0);
    for w in traj.s.windows(2) {
        assert!(w[1] >= w[0]);
    }
    assert!(traj.s.iter().all(|&x| (0.0..=1.0).contains(&x)));
    assert!(traj.sd.iter().all(|&x| x >= 0.0));
}

#[test]
fn joint_velocity_matches_finite_differences_of_position() {
    // central differences of q over 2dt against q̇ = f'(s) ṡ: error O(dt²) away from nodes,
    // where s̈ jumps; with dt = 1e-4 and 20 intervals the bound 1e-5 rad/s is generous
    let (s, b) = parabola_profile(20);
    let dt = 1e-4;
    let traj = sample_profile(&SinePath::two_axis(), &[], &s, &b, dt).unwrap();
    let dof = traj.dof;
    let mut checked = 0;
    for i in 1..traj.len() - 2 {
        for j in 0..dof {
            let fd = (traj.q[(i + 1) * dof + j] - traj.q[(i - 1) * dof + j]) / (2.0 * dt);
            assert!(
                (fd - traj.qd[i * dof + j]).abs() < 1e-5,
                "sample {i} joint {j}: fd {fd} vs {}",
                traj.qd[i * dof + j]
            );
            checked += 1;
        }
    }
    assert!(checked > 1000);
}

#[test]
fn joint_acceleration_matches_finite_differences_of_velocity_inside_intervals() {
    let (s, b) = parabola_profile(20);
    let dt = 1e-4;
    let law = TimeLaw::new(&s, &b).unwrap();
    let traj = sample_profile(&SinePath::two_axis(), &[], &s, &b, dt).unwrap();
    let nodes = law.node_times();
    let near_node = |t: f64| nodes.iter().any(|&tk| (t - tk).abs() < 2.0 * dt);
    let dof = traj.dof;
    for i in 1..traj.len() - 2 {
        if near_node(traj.t[i]) {
            continue;
        }
        for j in 0..dof {
            let fd = (traj.qd[(i + 1) * dof + j] - traj.qd[(i - 1) * dof + j]) / (2.0 * dt);
            assert!((fd - traj.qdd[i * dof + j]).abs() < 1e-4, "sample {i} joint {j}");
        }
    }
}

#[test]
fn inputs_are_the_dynamics_evaluated_on_the_sampled_motion() {
    // τ from the rows (m a + c b + d √b) against M q̈ + D q̇ from the sampled q̇, q̈
    let model = DiagonalDynamics { mass: vec![1.0, 1.5], damping: vec![0.5, 0.3] };
    let (s, b) = parabola_profile(30);
    let traj = sample_profile(&SinePath::two_axis(), &[&model], &s, &b, 0.01).unwrap();
    assert_eq!(traj.inputs, 2);
    assert_eq!(traj.input_joints, vec![0, 1]);
    assert_eq!(traj.tau.len(), traj.len() * 2);
    for i in 0..traj.len() {
        for j in 0..2 {
            let expected = model.mass[j] * traj.qdd[i * 2 + j] + model.damping[j] * traj.qd[i * 2 + j];
            assert!((traj.tau[i * 2 + j] - expected).abs() < 1e-12, "sample {i} joint {j}");
        }
    }
}

#[test]
fn no_input_rows_give_an_empty_input_table() {
    let (s, b) = parabola_profile(10);
    let traj = sample_profile(&SinePath::two_axis(), &[], &s, &b, 0.05).unwrap();
    assert_eq!(traj.inputs, 0);
    assert!(traj.tau.is_empty());
    assert_eq!(traj.tau_at(0), Some(&[][..]));
}

#[test]
fn bad_sample_times_are_errors() {
    let (s, b) = parabola_profile(10);
    let path = SinePath::two_axis();
    for dt in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        let err = sample_profile(&path, &[], &s, &b, dt).unwrap_err();
        assert!(matches!(err, TrajectoryError::InvalidSampleTime { .. }), "dt = {dt}: {err:?}");
    }
    let err = sample_profile(&path, &[], &s, &b, 1e-12).unwrap_err();
    assert!(matches!(err, TrajectoryError::TooManySamples { max: MAX_SAMPLES, .. }), "{err:?}");
}

#[test]
fn bad_profiles_are_errors_naming_the_index() {
    assert_eq!(TimeLaw::new(&[0.0], &[1.0]).unwrap_err(), TrajectoryError::TooShort { got: 1 });
    assert_eq!(TimeLaw::new(&[0.0, 1.0], &[1.0]).unwrap_err(), TrajectoryError::LengthMismatch { grid: 2, b: 1 });
    assert_eq!(
        TimeLaw::new(&[0.0, 0.5, 0.5], &[0.0, 1.0, 0.0]).unwrap_err(),
        TrajectoryError::NotIncreasing { index: 2, s: 0.5 }
    );
    assert_eq!(
        TimeLaw::new(&[0.0, 0.5, 1.0], &[0.0, f64::NAN, 0.0]).unwrap_err(),
        TrajectoryError::NonFinite { what: "b", index: 1 }
    );
    assert!(matches!(
        TimeLaw::new(&[0.0, 0.5, 1.0], &[0.0, -0.1, 0.0]).unwrap_err(),
        TrajectoryError::NegativeSpeed { index: 1, .. }
    ));
    assert_eq!(
        TimeLaw::new(&[0.0, 0.5, 1.0, 1.5], &[1.0, 0.0, 0.0, 1.0]).unwrap_err(),
        TrajectoryError::Stall { interval: 1, s0: 0.5, s1: 1.0 }
    );
}

#[test]
fn round_off_negative_speeds_read_as_rest() {
    let law = TimeLaw::new(&[0.0, 1.0], &[-1e-15, 4.0]).unwrap();
    assert!((law.traversal_time() - 1.0).abs() < 1e-12);
}

// --- second-order laws: s̈ linear in s on each interval ----------------------------------

/// `b` at fraction `sigma` of interval `k`, in the brief's form.
fn b_quadratic(s: &[f64], b: &[f64], delta: &[f64], k: usize, sigma: f64) -> f64 {
    let ds = s[k + 1] - s[k];
    (1.0 - sigma) * b[k] + sigma * b[k + 1] + ds * (sigma * sigma - sigma) * delta[k]
}

/// `s̈ = a_k + (σ − ½) δ_k` at fraction `sigma` of interval `k`.
fn a_quadratic(s: &[f64], b: &[f64], delta: &[f64], k: usize, sigma: f64) -> f64 {
    (b[k + 1] - b[k]) / (2.0 * (s[k + 1] - s[k])) + (sigma - 0.5) * delta[k]
}

/// A Chebyshev-like grid on `[0, 1]` (finer at the ends), so intervals differ in length.
fn cosine_grid(n: usize) -> Vec<f64> {
    let mut s: Vec<f64> = (0..=n).map(|k| 0.5 * (1.0 - (std::f64::consts::PI * k as f64 / n as f64).cos())).collect();
    (s[0], s[n]) = (0.0, 1.0);
    s
}

/// A rest-to-rest profile with `s̈` jumping at every node: `b_k` in `[0.2, 2]`, `δ_k` of
/// both signs, up to 0.8 of what keeps `b > 0` where `δ_k > 0` (seeded, reproducible).
fn jumping_profile(n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut state = 0x2545_f491_4f6c_dd1d_u64;
    let mut uniform = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let s = cosine_grid(n);
    let mut b: Vec<f64> = (0..=n).map(|_| 0.2 + 1.8 * uniform()).collect();
    (b[0], b[n]) = (0.0, 0.0);
    let delta = (0..n)
        .map(|k| {
            let ds = s[k + 1] - s[k];
            let r = 2.0 * uniform() - 1.0;
            let room = (b[k].sqrt() + b[k + 1].sqrt()).powi(2) / ds;
            if r > 0.0 {
                0.8 * r * room
            } else {
                20.0 * r
            }
        })
        .collect();
    (s, b, delta)
}

/// A profile with `s̈` continuous and piecewise linear in `s`, node values
/// `A(s) = 1.2 cos 5s + 0.2`, from `b_0 = 0.5`: `b_{k+1} = b_k + Δs (A_k + A_{k+1})`.
fn continuous_profile(n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
    let s = cosine_grid(n);
    let acc: Vec<f64> = s.iter().map(|&x| 1.2 * (5.0 * x).cos() + 0.2).collect();
    let mut b = vec![0.5];
    for k in 0..n {
        b.push(b[k] + (s[k + 1] - s[k]) * (acc[k] + acc[k + 1]));
    }
    let delta = (0..n).map(|k| acc[k + 1] - acc[k]).collect();
    (s, b, delta, acc)
}

#[test]
fn zero_delta_law_is_the_constant_acceleration_law_bit_for_bit() {
    let (s, b) = parabola_profile(50);
    let old = TimeLaw::new(&s, &b).unwrap();
    // the constant-acceleration law itself is still the linear formula, bit for bit
    let mut t = 0.0;
    for k in 0..50 {
        assert_eq!(old.node_times()[k], t, "node {k}");
        t += 2.0 * (s[k + 1] - s[k]) / (b[k].sqrt() + b[k + 1].sqrt());
    }
    assert_eq!(old.traversal_time(), t);
    for law in [TimeLaw::with_delta(&s, &b, &[0.0; 50]).unwrap(), TimeLaw::with_delta(&s, &b, &[]).unwrap()] {
        assert_eq!(law.node_times(), old.node_times());
        assert_eq!(law.interval_accelerations(), old.interval_accelerations());
        assert_eq!(law.deltas(), &[0.0; 50][..]);
        for i in 0..=1000 {
            let t = i as f64 * old.traversal_time() / 1000.0;
            assert_eq!(law.at(t, 0), old.at(t, 0), "t = {t}");
        }
    }
}

#[test]
fn harmonic_profile_is_timed_exactly_on_any_grid() {
    // b = 4s(1 − s) is quadratic in s, so with δ_k = −4Δs_k the law holds it exactly:
    // s̈ = 2 − 4s, s(t) = (1 − cos 2t)/2, ṡ = sin 2t, T = π/2 whatever the grid
    for n in [1, 3, 20, 200] {
        for s in [uniform_grid(n), cosine_grid(n)] {
            let b: Vec<f64> = s.iter().map(|&x| 4.0 * x * (1.0 - x)).collect();
            let delta: Vec<f64> = s.windows(2).map(|w| -4.0 * (w[1] - w[0])).collect();
            let law = TimeLaw::with_delta(&s, &b, &delta).unwrap();
            let half_pi = std::f64::consts::FRAC_PI_2;
            assert!((law.traversal_time() - half_pi).abs() < 1e-13, "N = {n}: T = {}", law.traversal_time());
            let mut hint = 0;
            for i in 0..=500 {
                let t = i as f64 * half_pi / 500.0;
                let st = law.at(t, hint);
                hint = st.interval;
                assert!((st.s - 0.5 * (1.0 - (2.0 * t).cos())).abs() < 1e-13, "N = {n}, t = {t}: s = {}", st.s);
                assert!((st.sd - (2.0 * t).sin()).abs() < 1e-12, "N = {n}, t = {t}: ṡ = {}", st.sd);
                assert!((st.sdd - 2.0 * (2.0 * t).cos()).abs() < 1e-12, "N = {n}, t = {t}");
            }
        }
    }
}

#[test]
fn sampled_states_lie_on_a_quadratic_profile_with_jumps() {
    let (s, b, delta) = jumping_profile(12);
    let law = TimeLaw::with_delta(&s, &b, &delta).unwrap();
    // node times: the sum of quadrature interval times
    let mut t_node = 0.0;
    for k in 0..12 {
        assert!((law.node_times()[k] - t_node).abs() <= 1e-12 * t_node, "node {k}");
        t_node += quadrature::duration(s[k + 1] - s[k], b[k], b[k + 1], delta[k]);
    }
    assert!((law.traversal_time() - t_node).abs() <= 1e-12 * t_node);
    let traj = sample_law(&SinePath::two_axis(), &[], &law, 1e-3).unwrap();
    let last = traj.len() - 1;
    assert_eq!((traj.t[last], traj.s[last], traj.sd[last]), (law.traversal_time(), 1.0, 0.0));
    let mut hint = 0;
    for i in 0..traj.len() {
        let st = law.at(traj.t[i], hint);
        hint = st.interval;
        assert_eq!((st.s, st.sd, st.sdd), (traj.s[i], traj.sd[i], traj.sdd[i]));
        let k = st.interval;
        let sigma = (st.s - s[k]) / (s[k + 1] - s[k]);
        let bk = b_quadratic(&s, &b, &delta, k, sigma);
        assert!((st.sd * st.sd - bk).abs() <= 1e-10 * bk.max(1.0), "sample {i}: ṡ² = {} vs b(s) = {bk}", st.sd * st.sd);
        assert!((st.sdd - a_quadratic(&s, &b, &delta, k, sigma)).abs() <= 1e-10, "sample {i}");
        // the sample's time is the node time plus the quadrature time to its s
        let t_ref = law.node_times()[k] + quadrature::time_to(s[k + 1] - s[k], b[k], b[k + 1], delta[k], sigma);
        assert!((traj.t[i] - t_ref).abs() <= 1e-11, "sample {i}: t = {} but s is reached at {t_ref}", traj.t[i]);
        if i > 0 {
            assert!(traj.s[i] >= traj.s[i - 1], "s not monotone at sample {i}");
        }
    }
}

#[test]
fn motion_agrees_with_an_rk4_integration_of_s_ddot_of_s() {
    // s̈ = A(s) (continuous, piecewise linear) integrated in time by RK4 with h = 5e-5 s,
    // compared every 10 ms until shortly before the end of the path
    let (s, b, delta, acc) = continuous_profile(16);
    let law = TimeLaw::with_delta(&s, &b, &delta).unwrap();
    let a_of = |x: f64| {
        let k = s.partition_point(|&node| node <= x).clamp(1, s.len() - 1) - 1;
        let sigma = (x - s[k]) / (s[k + 1] - s[k]);
        acc[k] + sigma * (acc[k + 1] - acc[k])
    };
    let (h, per_sample) = (5e-5, 200);
    let (mut x, mut v, mut t) = (0.0, b[0].sqrt(), 0.0);
    let mut worst = 0.0_f64;
    let mut hint = 0;
    while t + per_sample as f64 * h < law.traversal_time() - 0.05 {
        for _ in 0..per_sample {
            let (k1x, k1v) = (v, a_of(x));
            let (k2x, k2v) = (v + 0.5 * h * k1v, a_of(x + 0.5 * h * k1x));
            let (k3x, k3v) = (v + 0.5 * h * k2v, a_of(x + 0.5 * h * k2x));
            let (k4x, k4v) = (v + h * k3v, a_of(x + h * k3x));
            x += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
            v += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        }
        t += per_sample as f64 * h;
        let st = law.at(t, hint);
        hint = st.interval;
        worst = worst.max((st.s - x).abs()).max((st.sd - v).abs());
    }
    assert!(t > 0.9 * law.traversal_time(), "compared up to {t} of {}", law.traversal_time());
    assert!(worst < 1e-9, "largest difference to RK4 in s or ṡ: {worst:e}");
}

#[test]
fn joint_values_follow_the_chain_rule_on_a_quadratic_profile() {
    // q̇, q̈ against central differences of q, q̇ (s̈ continuous, so everywhere but near the
    // kinks of s̈ at the nodes), and τ = M q̈ + D q̇ at every sample
    let (s, b, delta, _) = continuous_profile(16);
    let law = TimeLaw::with_delta(&s, &b, &delta).unwrap();
    let model = DiagonalDynamics { mass: vec![1.0, 1.5], damping: vec![0.5, 0.3] };
    let dt = 1e-4;
    let traj = sample_law(&SinePath::two_axis(), &[&model], &law, dt).unwrap();
    let near_node = |t: f64| law.node_times().iter().any(|&tk| (t - tk).abs() < 2.0 * dt);
    let mut checked = 0;
    for i in 1..traj.len() - 2 {
        for j in 0..2 {
            let tau = model.mass[j] * traj.qdd[i * 2 + j] + model.damping[j] * traj.qd[i * 2 + j];
            assert!((traj.tau[i * 2 + j] - tau).abs() < 1e-12, "sample {i} joint {j}");
            if near_node(traj.t[i]) {
                continue;
            }
            let fd_q = (traj.q[(i + 1) * 2 + j] - traj.q[(i - 1) * 2 + j]) / (2.0 * dt);
            let fd_qd = (traj.qd[(i + 1) * 2 + j] - traj.qd[(i - 1) * 2 + j]) / (2.0 * dt);
            assert!((fd_q - traj.qd[i * 2 + j]).abs() < 1e-6, "sample {i} joint {j}: q̇");
            assert!((fd_qd - traj.qdd[i * 2 + j]).abs() < 1e-5, "sample {i} joint {j}: q̈");
            checked += 1;
        }
    }
    assert!(checked > 10_000);
}

#[test]
fn node_states_carry_the_acceleration_at_the_ends_of_their_intervals() {
    let (s, b, delta) = jumping_profile(6);
    let law = TimeLaw::with_delta(&s, &b, &delta).unwrap();
    for k in 0..6 {
        let (start, end) = law.end_accelerations(k).unwrap();
        assert!((start - a_quadratic(&s, &b, &delta, k, 0.0)).abs() < 1e-12);
        assert!((end - a_quadratic(&s, &b, &delta, k, 1.0)).abs() < 1e-12);
        assert!((end - start - delta[k]).abs() < 1e-12);
        // a node belongs to the interval starting there
        let st = law.at(law.node_times()[k], 0);
        assert_eq!((st.interval, st.s), (k, s[k]));
        assert!((st.sdd - start).abs() < 1e-12);
    }
    let st = law.at(law.traversal_time(), 0);
    assert_eq!((st.interval, st.s, st.sd), (5, 1.0, 0.0));
    assert!((st.sdd - law.end_accelerations(5).unwrap().1).abs() < 1e-12);
    assert_eq!(law.end_accelerations(6), None);
}

#[test]
fn bad_deltas_are_errors_naming_the_interval() {
    let s = [0.0, 0.5, 1.0, 1.5];
    let b = [0.0, 1.0, 1.0, 0.0];
    assert_eq!(
        TimeLaw::with_delta(&s, &b, &[0.0; 2]).unwrap_err(),
        TrajectoryError::DeltaLength { intervals: 3, delta: 2 }
    );
    let err = TimeLaw::with_delta(&s, &b, &[0.0, f64::NAN, 0.0]).unwrap_err();
    assert!(matches!(err, TrajectoryError::InvalidDelta { interval: 1, s0: 0.5, s1: 1.0, .. }), "{err:?}");
    let far = [0.0, 10.0];
    let err = TimeLaw::with_delta(&far, &[1.0, 1.0], &[1e308]).unwrap_err();
    assert!(matches!(err, TrajectoryError::InvalidDelta { interval: 0, .. }), "{err:?}");
    // δ = 20 on interval 1: b = 1 − 10 σ (1 − σ) falls to −1.5 at its middle, s = 0.75
    let err = TimeLaw::with_delta(&s, &b, &[0.0, 20.0, 0.0]).unwrap_err();
    assert_eq!(
        err,
        TrajectoryError::NegativeSpeedBetweenNodes { interval: 1, s0: 0.5, s1: 1.0, s: 0.75, b: -1.5, delta: 20.0 }
    );
    let text = err.to_string();
    assert!(text.contains("interval 1") && text.contains("s = 0.75") && text.contains("δ = 20"), "{text}");
    // δ = 8: b = (1 − 2σ)² touches zero at s = 0.75, where the path would stop for ever
    let err = TimeLaw::with_delta(&s, &b, &[0.0, 8.0, 0.0]).unwrap_err();
    assert_eq!(err, TrajectoryError::StallWithin { interval: 1, s0: 0.5, s1: 1.0, s: 0.75 });
    assert!(err.to_string().contains("interval 1 (s = 0.5 … 1)"), "{err}");
    // from rest at s = 0 with s̈(0) = a_0 − δ/2 = 0: b = σ², never leaves
    let err = TimeLaw::with_delta(&s, &b, &[2.0, 0.0, 0.0]).unwrap_err();
    assert_eq!(err, TrajectoryError::StallWithin { interval: 0, s0: 0.0, s1: 0.5, s: 0.0 });
    // rest at both ends stays a stall unless s̈ falls across the interval
    let rest = [0.0, 1.0, 0.0, 0.0, 1.0];
    let grid = [0.0, 0.5, 1.0, 1.5, 2.0];
    for d in [0.0, 1.0] {
        let err = TimeLaw::with_delta(&grid, &rest, &[0.0, 0.0, d, 0.0]).unwrap_err();
        assert_eq!(err, TrajectoryError::Stall { interval: 2, s0: 1.0, s1: 1.5 });
    }
    let law = TimeLaw::with_delta(&grid, &rest, &[0.0, 0.0, -2.0, 0.0]).unwrap();
    let stop = law.node_times()[3] - law.node_times()[2];
    assert!((stop - std::f64::consts::PI * (0.5_f64 / 2.0).sqrt()).abs() < 1e-14, "{stop}");
}

// --- from a solved problem -------------------------------------------------------------

mod solved {
    use std::sync::Arc;

    use pvc_opt::models::{AccelerationLimits, LinearDynamics, VelocityLimits};
    use pvc_opt::path::{CubicSpline, Line, SplineOptions};
    use pvc_opt::problem::Problem;
    use pvc_opt::solve::{solve, Backend, SolveSettings};
    use pvc_opt::trajectory::{sample, TimeLaw, TrajectoryError};

    fn settings(intervals: usize) -> SolveSettings {
        SolveSettings { intervals, backend: Backend::Socp, ..SolveSettings::default() }
    }

    /// The thesis's example (eq. 2.8–2.11): `M = diag(1, 1.5)`, `D = diag(0.5, 0.3)`,
    /// `|τ| ≤ 1`, `f(s) = [4, 1] s`, rest to rest.
    fn thesis_example() -> Problem {
        let line = Line::new(&[0.0, 0.0], &[4.0, 1.0]).unwrap();
        let model = LinearDynamics::diagonal(&[1.0, 1.5], &[0.5, 0.3], vec![-1.0; 2], vec![1.0; 2]).unwrap();
        Problem::new(Arc::new(line)).with(model)
    }

    #[test]
    fn inputs_stay_within_bounds_between_nodes_on_a_line() {
        // on a line f'' = 0, so τ = m a_k + d ṡ(t): linear in t on each interval, hence
        // bounded by its values at the two ends, which the solver bounded (both-ends rows)
        let problem = thesis_example();
        let sol = solve(&problem, &settings(100)).unwrap();
        let traj = sample(&sol, &problem, 1e-3).unwrap();
        assert_eq!(traj.inputs, 2);
        let worst = traj.tau.iter().fold(0.0_f64, |m, t| m.max(t.abs()));
        assert!(worst <= 1.0 + 1e-6, "largest |τ| at the samples: {worst}");
        // τ1 is on its bound along the path (thesis Fig. 2.3), up to the discretisation: with
        // a_k constant, τ1 = m a_k + d1 ṡ(t) reaches the bound at one end of interval k and
        // departs from it by at most d1 |ṡ_{k+1} − ṡ_k| (d1 = D11 f'_1 = 0.5 · 4)
        let law = TimeLaw::new(&sol.s, &sol.b).unwrap();
        let (mut hint, mut off) = (0, 0);
        for i in 0..traj.len() {
            let st = law.at(traj.t[i], hint);
            hint = st.interval;
            let k = st.interval;
            let slack = 2.0 * (sol.v1[k + 1] - sol.v1[k]).abs() + 1e-6;
            if traj.tau[i * 2].abs() < 1.0 - slack {
                off += 1;
            }
        }
        // the only exception: the few intervals around the switch from +1 to −1
        assert!(off as f64 <= 0.01 * traj.len() as f64, "{off} of {} samples off the bound", traj.len());
    }

    #[test]
    fn last_sample_is_the_solutions_traversal_time() {
        let problem = thesis_example();
        let sol = solve(&problem, &settings(50)).unwrap();
        let traj = sol.trajectory(&problem, 0.004).unwrap();
        let t_last = traj.t[traj.len() - 1];
        assert!((t_last - sol.traversal_time).abs() <= 1e-9 * sol.traversal_time, "{t_last} vs {}", sol.traversal_time);
        assert!(sol.traversal_time - traj.t[traj.len() - 2] <= 0.004);
        assert_eq!(traj.q_at(traj.len() - 1).unwrap(), &[4.0, 1.0]);
        assert_eq!(traj.qd_at(traj.len() - 1).unwrap(), &[0.0, 0.0]);
    }

    #[test]
    fn sampled_joint_speeds_respect_the_velocity_limits() {
        let waypoints = [0.0, 0.0, 0.0, 0.6, -0.4, 0.3, 1.0, 0.2, -0.5, 1.4, 0.9, 0.2];
        let spline = CubicSpline::through_waypoints(&waypoints, 3, &SplineOptions::default()).unwrap();
        let qd_max = vec![1.0, 0.8, 1.2];
        let problem = Problem::new(Arc::new(spline))
            .with(VelocityLimits { qd_max: qd_max.clone() })
            .with(AccelerationLimits::symmetric(vec![4.0, 4.0, 6.0]).unwrap());
        let sol = solve(&problem, &settings(100)).unwrap();
        let traj = sample(&sol, &problem, 1e-3).unwrap();
        let mut worst = 0.0_f64;
        for i in 0..traj.len() {
            for (j, &v) in traj.qd_at(i).unwrap().iter().enumerate() {
                worst = worst.max(v.abs() / qd_max[j] - 1.0);
            }
        }
        // b is capped by the smallest bmax sampled over each interval (rows.rs); between those
        // samples bmax can dip by O(Δs²): far below 1e-4 of the limit at N = 100
        assert!(worst <= 1e-4, "largest relative overspeed at the samples: {worst:e}");
        // and the limits do bind somewhere (the test would be vacuous otherwise)
        assert!(worst > -1e-3, "no joint reaches its limit: {worst}");
    }

    #[test]
    fn a_problem_of_another_dof_is_an_error() {
        let problem = thesis_example();
        let sol = solve(&problem, &settings(20)).unwrap();
        let other = Problem::new(Arc::new(Line::new(&[0.0; 3], &[1.0; 3]).unwrap()));
        assert_eq!(sample(&sol, &other, 0.01).unwrap_err(), TrajectoryError::DofMismatch { path: 3, expected: 2 });
    }
}
