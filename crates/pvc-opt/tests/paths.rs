//! Paths for the optimiser (`pvc_opt::path`): interpolating splines, least-squares fits of
//! noisy recordings, lines, user paths, and the errors bad input gets.
//!
//! Every number is checked against something computed independently of the code under
//! test: closed-form polynomials, chord lengths summed here, finite differences, or a
//! re-evaluation of the returned spline.

use pvc_opt::path::{
    Boundary, CubicSpline, FitOptions, FnPath, Line, Parametrisation, PathError, PathEval, SplineOptions,
};

// ---------------------------------------------------------------- helpers

/// splitmix64: a seeded, dependency-free generator for reproducible test data.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1).
    fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Standard normal (Box–Muller).
    fn normal(&mut self) -> f64 {
        let u1 = 1.0 - self.uniform();
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

fn eval(path: &dyn PathEval, s: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = path.dof();
    let (mut q, mut dq, mut ddq) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    path.eval(s, &mut q, &mut dq, &mut ddq);
    (q, dq, ddq)
}

/// Random waypoints, 6 joints, with steps of 0.05–0.5 rad per joint (never repeated).
fn random_waypoints(rng: &mut Rng, m: usize, dof: usize) -> Vec<f64> {
    let mut w = vec![0.0; m * dof];
    for i in 1..m {
        for j in 0..dof {
            let sign = if rng.uniform() < 0.5 { -1.0 } else { 1.0 };
            w[i * dof + j] = w[(i - 1) * dof + j] + sign * (0.05 + 0.45 * rng.uniform());
        }
    }
    w
}

/// Chord-length parameters, computed here independently of the library.
fn chord_parameters(w: &[f64], dof: usize) -> Vec<f64> {
    let m = w.len() / dof;
    let mut s = vec![0.0];
    for i in 1..m {
        let d: f64 = (0..dof).map(|j| (w[i * dof + j] - w[(i - 1) * dof + j]).powi(2)).sum();
        s.push(s[i - 1] + d.sqrt());
    }
    let total = s[m - 1];
    s.iter().map(|x| x / total).collect()
}

/// Value, slope and curvature of segment `i`, joint `j`, at local `t`, from the raw
/// coefficients (the layout documented on `CubicSplineRef`).
fn piece(sp: &CubicSpline, i: usize, j: usize, t: f64) -> [f64; 3] {
    let k = (i * sp.dof() + j) * 4;
    let c = &sp.coeffs()[k..k + 4];
    [
        c[0] + c[1] * t + c[2] * t * t + c[3] * t * t * t,
        c[1] + 2.0 * c[2] * t + 3.0 * c[3] * t * t,
        2.0 * c[2] + 6.0 * c[3] * t,
    ]
}

/// Largest disagreement of value, slope and curvature between the two sides of every
/// interior breakpoint, each relative to that quantity's magnitude over the spline.
fn c2_jumps(sp: &CubicSpline) -> [f64; 3] {
    let b = sp.breaks();
    let mut scale = [0.0f64; 3];
    let mut jump = [0.0f64; 3];
    for i in 0..b.len() - 1 {
        for j in 0..sp.dof() {
            let h = b[i + 1] - b[i];
            let left_end = piece(sp, i, j, h);
            for d in 0..3 {
                scale[d] = scale[d].max(left_end[d].abs()).max(piece(sp, i, j, 0.0)[d].abs());
            }
            if i + 1 < b.len() - 1 {
                let right_start = piece(sp, i + 1, j, 0.0);
                for d in 0..3 {
                    jump[d] = jump[d].max((left_end[d] - right_start[d]).abs());
                }
            }
        }
    }
    [jump[0] / scale[0], jump[1] / scale[1], jump[2] / scale[2]]
}

fn all_boundaries(dof: usize) -> Vec<Boundary> {
    vec![
        Boundary::NotAKnot,
        Boundary::Natural,
        Boundary::zero_slopes(dof),
        Boundary::Clamped {
            start: (0..dof).map(|j| 0.3 * j as f64 - 0.5).collect(),
            end: (0..dof).map(|j| 1.0 - 0.2 * j as f64).collect(),
        },
    ]
}

fn options(parametrisation: Parametrisation, boundary: Boundary) -> SplineOptions {
    SplineOptions { parametrisation, boundary }
}

// ---------------------------------------------------------------- interpolation

#[test]
fn interpolant_passes_through_every_waypoint_at_its_chord_length_parameter() {
    let mut rng = Rng(1);
    for m in [2, 3, 4, 5, 12] {
        let w = random_waypoints(&mut rng, m, 6);
        let s = chord_parameters(&w, 6);
        for boundary in all_boundaries(6) {
            let sp = CubicSpline::through_waypoints(&w, 6, &options(Parametrisation::ChordLength, boundary.clone()))
                .unwrap();
            for (i, (&si, &bi)) in s.iter().zip(sp.breaks()).enumerate() {
                assert!((si - bi).abs() < 1e-15, "m={m} {boundary:?}: break {i} = {bi}, chord length {si}");
                let (q, _, _) = eval(&sp, si);
                for j in 0..6 {
                    let err = (q[j] - w[i * 6 + j]).abs();
                    assert!(err < 1e-13, "m={m} {boundary:?}: waypoint {i} joint {j} off by {err}");
                }
            }
        }
    }
}

#[test]
fn uniform_parametrisation_places_waypoints_evenly() {
    let w = random_waypoints(&mut Rng(2), 7, 3);
    let sp = CubicSpline::through_waypoints(&w, 3, &options(Parametrisation::Uniform, Boundary::NotAKnot)).unwrap();
    for (i, &b) in sp.breaks().iter().enumerate() {
        assert!((b - i as f64 / 6.0).abs() < 1e-15);
        let (q, _, _) = eval(&sp, b);
        for j in 0..3 {
            assert!((q[j] - w[i * 3 + j]).abs() < 1e-13);
        }
    }
}

#[test]
fn interpolant_is_c2_at_every_interior_knot() {
    let mut rng = Rng(3);
    for m in [3, 4, 5, 20] {
        let w = random_waypoints(&mut rng, m, 6);
        for p in [Parametrisation::ChordLength, Parametrisation::Uniform] {
            for boundary in all_boundaries(6) {
                let sp = CubicSpline::through_waypoints(&w, 6, &options(p, boundary.clone())).unwrap();
                let jumps = c2_jumps(&sp);
                assert!(jumps.iter().all(|&x| x < 1e-12), "m={m} {p:?} {boundary:?}: jumps {jumps:?}");
            }
        }
    }
}

#[test]
fn derivatives_match_central_finite_differences() {
    let w = random_waypoints(&mut Rng(4), 9, 6);
    let sp = CubicSpline::through_waypoints(&w, 6, &SplineOptions::default()).unwrap();
    let b = sp.breaks().to_vec();
    let e = 1e-6;
    for i in 0..b.len() - 1 {
        // away from the breakpoints, so both sides of the difference lie on one cubic
        for frac in [0.25, 0.5, 0.8] {
            let s = b[i] + frac * (b[i + 1] - b[i]);
            let (_, dq, ddq) = eval(&sp, s);
            let (qp, dqp, _) = eval(&sp, s + e);
            let (qm, dqm, _) = eval(&sp, s - e);
            for j in 0..6 {
                let fd1 = (qp[j] - qm[j]) / (2.0 * e);
                let fd2 = (dqp[j] - dqm[j]) / (2.0 * e);
                assert!((fd1 - dq[j]).abs() < 1e-6 * (1.0 + dq[j].abs()), "f' at s={s}, joint {j}: {} vs {fd1}", dq[j]);
                assert!(
                    (fd2 - ddq[j]).abs() < 1e-5 * (1.0 + ddq[j].abs()),
                    "f'' at s={s}, joint {j}: {} vs {fd2}",
                    ddq[j]
                );
            }
        }
    }
}

#[test]
fn natural_boundary_has_zero_curvature_at_both_ends() {
    let mut rng = Rng(5);
    for m in [2, 3, 4, 10] {
        let w = random_waypoints(&mut rng, m, 6);
        let sp =
            CubicSpline::through_waypoints(&w, 6, &options(Parametrisation::ChordLength, Boundary::Natural)).unwrap();
        for s in [0.0, 1.0] {
            let (_, _, ddq) = eval(&sp, s);
            assert!(ddq.iter().all(|x| x.abs() < 1e-10), "m={m}: f''({s}) = {ddq:?}");
        }
    }
}

#[test]
fn clamped_boundary_has_the_given_end_slopes() {
    let mut rng = Rng(6);
    for m in [2, 3, 6] {
        let w = random_waypoints(&mut rng, m, 6);
        for boundary in all_boundaries(6).into_iter().skip(2) {
            let Boundary::Clamped { start, end } = &boundary else { unreachable!() };
            let sp = CubicSpline::through_waypoints(&w, 6, &options(Parametrisation::ChordLength, boundary.clone()))
                .unwrap();
            let (_, d0, _) = eval(&sp, 0.0);
            let (_, d1, _) = eval(&sp, 1.0);
            for j in 0..6 {
                assert!((d0[j] - start[j]).abs() < 1e-10 && (d1[j] - end[j]).abs() < 1e-10, "m={m} joint {j}");
            }
        }
    }
}

#[test]
fn not_a_knot_reproduces_a_cubic_polynomial_exactly_on_uniform_parametrisation() {
    // p(s) = 0.2 − 1.5 s + 3 s² − 2.2 s³ and a second joint with other coefficients
    let polys = [[0.2, -1.5, 3.0, -2.2], [-0.4, 0.7, -0.9, 1.6]];
    let p = |c: &[f64; 4], s: f64| {
        [
            c[0] + s * (c[1] + s * (c[2] + s * c[3])),
            c[1] + s * (2.0 * c[2] + 3.0 * s * c[3]),
            2.0 * c[2] + 6.0 * c[3] * s,
        ]
    };
    for m in [4, 5, 9, 30] {
        let w: Vec<f64> = (0..m).flat_map(|i| polys.iter().map(move |c| p(c, i as f64 / (m - 1) as f64)[0])).collect();
        let sp = CubicSpline::through_waypoints(&w, 2, &options(Parametrisation::Uniform, Boundary::NotAKnot)).unwrap();
        for k in 0..=200 {
            let s = k as f64 / 200.0;
            let (q, dq, ddq) = eval(&sp, s);
            for (j, c) in polys.iter().enumerate() {
                let [f, df, ddf] = p(c, s);
                assert!((q[j] - f).abs() < 1e-13, "m={m} s={s}: f {} vs {f}", q[j]);
                assert!((dq[j] - df).abs() < 1e-11, "m={m} s={s}: f' {} vs {df}", dq[j]);
                assert!((ddq[j] - ddf).abs() < 1e-9, "m={m} s={s}: f'' {} vs {ddf}", ddq[j]);
            }
        }
    }
}

#[test]
fn not_a_knot_has_one_cubic_across_the_second_and_second_to_last_breakpoints() {
    let w = random_waypoints(&mut Rng(7), 8, 4);
    let sp = CubicSpline::through_waypoints(&w, 4, &SplineOptions::default()).unwrap();
    let segs = sp.segments();
    for j in 0..4 {
        let c3 = |i: usize| sp.coeffs()[(i * 4 + j) * 4 + 3];
        assert!((c3(0) - c3(1)).abs() < 1e-9 * c3(0).abs().max(1.0), "joint {j} at s_1");
        assert!((c3(segs - 2) - c3(segs - 1)).abs() < 1e-9 * c3(segs - 1).abs().max(1.0), "joint {j} at s_m-2");
    }
}

#[test]
fn two_waypoints_give_the_straight_line() {
    let (a, b) = ([0.1, -0.2, 0.3], [0.5, 0.2, -0.1]);
    let w = [a, b].concat();
    for boundary in [Boundary::NotAKnot, Boundary::Natural] {
        for p in [Parametrisation::ChordLength, Parametrisation::Uniform] {
            let sp = CubicSpline::through_waypoints(&w, 3, &options(p, boundary.clone())).unwrap();
            for s in [0.0, 0.3, 0.7, 1.0] {
                let (q, dq, ddq) = eval(&sp, s);
                for j in 0..3 {
                    assert!((q[j] - (a[j] + s * (b[j] - a[j]))).abs() < 1e-15);
                    assert!((dq[j] - (b[j] - a[j])).abs() < 1e-14);
                    assert_eq!(ddq[j], 0.0);
                }
            }
        }
    }
}

#[test]
fn three_waypoints_with_not_a_knot_give_the_parabola_through_them() {
    // one joint, uneven chord lengths: y = 1, 2, 0 at s = 0, s1, 1 (s1 from the chords)
    let w = [0.0, 1.0, 1.0, 2.0, 3.0, 0.0];
    let sp = CubicSpline::through_waypoints(&w, 2, &SplineOptions::default()).unwrap();
    let s1 = sp.breaks()[1];
    let expected_s1 = 2f64.sqrt() / (2f64.sqrt() + 8f64.sqrt()); // = 1/3
    assert!((s1 - expected_s1).abs() < 1e-15);
    // the Lagrange parabola through (0, y0), (s1, y1), (1, y2) for each joint
    let lagrange = |y: [f64; 3], s: f64| {
        let l0 = (s - s1) * (s - 1.0) / (s1 * 1.0);
        let l1 = s * (s - 1.0) / (s1 * (s1 - 1.0));
        let l2 = s * (s - s1) / (1.0 - s1);
        let curv = 2.0 * (y[0] / s1 - y[1] / (s1 * (1.0 - s1)) + y[2] / (1.0 - s1));
        (y[0] * l0 + y[1] * l1 + y[2] * l2, curv)
    };
    for k in 0..=50 {
        let s = k as f64 / 50.0;
        let (q, _, ddq) = eval(&sp, s);
        for (j, y) in [[0.0, 1.0, 3.0], [1.0, 2.0, 0.0]].into_iter().enumerate() {
            let (f, curv) = lagrange(y, s);
            assert!((q[j] - f).abs() < 1e-13, "joint {j} s={s}: {} vs {f}", q[j]);
            assert!((ddq[j] - curv).abs() < 1e-11, "joint {j} s={s}: f'' {} vs {curv}", ddq[j]);
        }
    }
}

#[test]
fn borrowed_view_evaluates_identically() {
    let w = random_waypoints(&mut Rng(8), 6, 6);
    let sp = CubicSpline::through_waypoints(&w, 6, &SplineOptions::default()).unwrap();
    let view = sp.as_ref();
    assert_eq!(view.breaks(), sp.breaks());
    for s in [0.0, 0.123, 0.5, 0.999, 1.0] {
        assert_eq!(eval(&sp, s), eval(&view, s));
    }
    let rebuilt = CubicSpline::from_parts(sp.breaks().to_vec(), sp.coeffs().to_vec(), 6).unwrap();
    assert_eq!(rebuilt, sp);
}

// ---------------------------------------------------------------- bad input: waypoints

#[test]
fn bad_waypoints_return_the_right_error() {
    let opts = SplineOptions::default();
    let err = |w: &[f64], dof| CubicSpline::through_waypoints(w, dof, &opts).unwrap_err();
    assert_eq!(err(&[], 2), PathError::TooFewWaypoints { got: 0, need: 2 });
    assert_eq!(err(&[1.0, 2.0], 2), PathError::TooFewWaypoints { got: 1, need: 2 });
    assert_eq!(err(&[1.0, 2.0, 3.0], 2), PathError::RaggedData { len: 3, dof: 2 });
    assert_eq!(err(&[1.0, 2.0], 0), PathError::ZeroDof);
    let mut w = random_waypoints(&mut Rng(9), 5, 3);
    w[3 * 3 + 2] = f64::NAN;
    assert_eq!(err(&w, 3), PathError::NonFinite { row: 3, joint: 2 });
    w[3 * 3 + 2] = f64::NEG_INFINITY;
    assert_eq!(err(&w, 3), PathError::NonFinite { row: 3, joint: 2 });
    let mut w = random_waypoints(&mut Rng(9), 5, 3);
    w.copy_within(6..9, 9); // waypoint 3 := waypoint 2
    for p in [Parametrisation::ChordLength, Parametrisation::Uniform] {
        let e = CubicSpline::through_waypoints(&w, 3, &options(p, Boundary::NotAKnot)).unwrap_err();
        assert_eq!(e, PathError::RepeatedWaypoint { index: 3 });
        assert!(e.to_string().contains("waypoint 3 (row 4 of the input) repeats waypoint 2"), "{e}");
    }
    let short = Boundary::Clamped { start: vec![0.0; 2], end: vec![0.0; 3] };
    let e = CubicSpline::through_waypoints(
        &random_waypoints(&mut Rng(1), 3, 3),
        3,
        &options(Parametrisation::Uniform, short),
    )
    .unwrap_err();
    assert!(matches!(e, PathError::DimensionMismatch { expected: 3, got: 2, .. }), "{e}");
    let nan_slope = Boundary::Clamped { start: vec![0.0; 3], end: vec![0.0, f64::NAN, 0.0] };
    let e = CubicSpline::through_waypoints(
        &random_waypoints(&mut Rng(1), 3, 3),
        3,
        &options(Parametrisation::Uniform, nan_slope),
    )
    .unwrap_err();
    assert_eq!(e, PathError::NonFinite { row: 1, joint: 1 });
}

#[test]
fn error_messages_name_the_row_and_joint_counting_from_one() {
    let e = PathError::NonFinite { row: 3, joint: 2 };
    assert_eq!(e.to_string(), "non-finite value in row 3 (row 4 counting from 1), joint 2 (q3)");
}

#[test]
fn inconsistent_parts_are_rejected() {
    assert!(matches!(CubicSpline::from_parts(vec![0.0, 1.0], vec![0.0; 3], 1), Err(PathError::Layout(_))));
    assert!(matches!(CubicSpline::from_parts(vec![0.0, 0.0], vec![0.0; 4], 1), Err(PathError::Layout(_))));
    let e = CubicSpline::from_parts(vec![0.0, 0.5, 1.0], vec![0.0, 0.0, 0.0, 0.0, 0.0, f64::NAN, 0.0, 0.0], 1);
    assert_eq!(e.unwrap_err(), PathError::NonFinite { row: 1, joint: 0 });
}

// ---------------------------------------------------------------- line and user paths

#[test]
fn line_has_constant_slope_and_no_curvature() {
    let (a, b) = ([0.1, -0.4], [0.6, 0.2]);
    let line = Line::new(&a, &b).unwrap();
    assert_eq!(line.s_range(), (0.0, 1.0));
    for s in [0.0, 0.25, 1.0] {
        let (q, dq, ddq) = eval(&line, s);
        for j in 0..2 {
            assert!((q[j] - (a[j] + s * (b[j] - a[j]))).abs() < 1e-15);
            assert_eq!(dq[j], b[j] - a[j]);
            assert_eq!(ddq[j], 0.0);
        }
    }
    // outside [0, 1] and NaN clamp to the ends
    assert_eq!(eval(&line, 2.0).0, b.to_vec());
    assert_eq!(eval(&line, f64::NAN).0, a.to_vec());
}

#[test]
fn bad_lines_return_the_right_error() {
    assert_eq!(Line::new(&[0.3, 0.1], &[0.3, 0.1]).unwrap_err(), PathError::RepeatedWaypoint { index: 1 });
    assert_eq!(Line::new(&[0.3, f64::INFINITY], &[0.3, 0.1]).unwrap_err(), PathError::NonFinite { row: 0, joint: 1 });
    assert_eq!(Line::new(&[0.3, 0.1], &[f64::NAN, 0.1]).unwrap_err(), PathError::NonFinite { row: 1, joint: 0 });
    assert!(matches!(
        Line::new(&[0.3], &[0.3, 0.1]).unwrap_err(),
        PathError::DimensionMismatch { expected: 1, got: 2, .. }
    ));
    assert_eq!(Line::new(&[], &[]).unwrap_err(), PathError::ZeroDof);
}

#[test]
fn fn_path_evaluates_the_callbacks_at_the_clamped_parameter() {
    // a circle arc in joints (q1, q2) = (cos s, sin s), s ∈ [0, π/2]
    let path = FnPath::new(
        2,
        (0.0, std::f64::consts::FRAC_PI_2),
        |s, q| q.copy_from_slice(&[s.cos(), s.sin()]),
        |s, q| q.copy_from_slice(&[-s.sin(), s.cos()]),
        |s, q| q.copy_from_slice(&[-s.cos(), -s.sin()]),
    )
    .unwrap();
    assert_eq!(path.dof(), 2);
    let (q, dq, ddq) = eval(&path, 0.5);
    assert_eq!((q[0], q[1]), (0.5f64.cos(), 0.5f64.sin()));
    assert_eq!((dq[0], ddq[1]), (-(0.5f64.sin()), -(0.5f64.sin())));
    let (q, _, _) = eval(&path, 10.0);
    assert_eq!(q, vec![std::f64::consts::FRAC_PI_2.cos(), 1.0]);
    // a slice shorter than dof is left alone, not indexed out of bounds
    let (mut q, mut dq, mut ddq) = ([7.0], [7.0], [7.0]);
    path.eval(0.1, &mut q, &mut dq, &mut ddq);
    assert_eq!(q, [7.0]);
}

#[test]
fn fn_path_rejects_a_bad_range() {
    let f = |_: f64, _: &mut [f64]| {};
    assert_eq!(FnPath::new(1, (1.0, 1.0), f, f, f).unwrap_err(), PathError::BadRange { s0: 1.0, sf: 1.0 });
    assert!(matches!(FnPath::new(1, (0.0, f64::NAN), f, f, f).unwrap_err(), PathError::BadRange { .. }));
    assert_eq!(FnPath::new(0, (0.0, 1.0), f, f, f).unwrap_err(), PathError::ZeroDof);
}

// ---------------------------------------------------------------- fitting recordings

/// A known smooth 3-joint motion sampled at 250 Hz for 12 s, with a 1.5 s pause in the
/// middle and exactly repeated samples at the end (a logger holding its value), plus
/// Gaussian noise of standard deviation `sigma`. Returns (noisy, clean).
fn recording(sigma: f64, seed: u64) -> (Vec<f64>, Vec<f64>) {
    let dt = 0.004;
    let n = 3000;
    let mut rng = Rng(seed);
    let (mut noisy, mut clean) = (Vec::new(), Vec::new());
    for k in 0..n {
        let t = k as f64 * dt;
        // time warp: progress u stops for 1.5 s at t ∈ [5, 6.5] (operator pause)
        let u = if t < 5.0 {
            t
        } else if t < 6.5 {
            5.0
        } else {
            t - 1.5
        };
        let u = u.min(9.5); // and holds at the end
        let q =
            [0.4 * (0.5 * u).sin(), 0.3 * (1.0 - (0.35 * u).cos()), -0.2 + 0.25 * (0.8 * u).sin() * (0.2 * u).cos()];
        let held = u >= 9.5;
        for qj in q {
            clean.push(qj);
            // the held end is recorded without noise: exact repeats
            noisy.push(if held { qj } else { qj + sigma * rng.normal() });
        }
    }
    (noisy, clean)
}

#[test]
fn fit_reports_its_true_largest_deviation_within_the_tolerance() {
    let (noisy, _) = recording(1e-4, 11);
    let tol = 1e-3;
    let (sp, rep) = CubicSpline::fit_recording(&noisy, 3, &FitOptions::with_tolerance(tol)).unwrap();
    assert_eq!(rep.samples, 3000);
    assert_eq!(rep.knots, sp.breaks().len());
    assert!(rep.tolerance_met && rep.max_deviation <= tol);
    // re-evaluate every sample independently through the PathEval interface
    assert_eq!(rep.sample_s.len(), 3000);
    assert!(rep.sample_s.windows(2).all(|w| w[1] >= w[0]));
    assert_eq!((rep.sample_s[0], rep.sample_s[2999]), (0.0, 1.0));
    let (mut max, mut at, mut sum_sq) = (0.0f64, (0, 0), 0.0);
    for (k, &s) in rep.sample_s.iter().enumerate() {
        let (q, _, _) = eval(&sp, s);
        for j in 0..3 {
            let e = (q[j] - noisy[k * 3 + j]).abs();
            sum_sq += e * e;
            if e > max {
                (max, at) = (e, (k, j));
            }
        }
    }
    assert_eq!(rep.max_deviation, max);
    assert_eq!((rep.worst_sample, rep.worst_joint), at);
    assert!((rep.rms_deviation - (sum_sq / 9000.0).sqrt()).abs() < 1e-15);
    println!(
        "3-joint test recording, tol {tol}: {} knots, max dev {:.3e}, rms {:.3e}",
        rep.knots, max, rep.rms_deviation
    );
}

/// Euclidean distance from point `p` to the polyline through the rows of `poly`.
fn distance_to_polyline(p: &[f64], poly: &[f64], dof: usize) -> f64 {
    let rows: Vec<&[f64]> = poly.chunks_exact(dof).collect();
    let mut best = f64::INFINITY;
    for w in rows.windows(2) {
        let (a, b) = (w[0], w[1]);
        let ab: f64 = (0..dof).map(|j| (b[j] - a[j]).powi(2)).sum();
        let t = if ab > 0.0 {
            ((0..dof).map(|j| (p[j] - a[j]) * (b[j] - a[j])).sum::<f64>() / ab).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let d2: f64 = (0..dof).map(|j| (a[j] + t * (b[j] - a[j]) - p[j]).powi(2)).sum();
        best = best.min(d2);
    }
    best.sqrt()
}

#[test]
fn fit_follows_the_clean_curve_better_than_the_noise_does() {
    let sigma = 1e-4;
    let (noisy, clean) = recording(sigma, 12);
    let tol = 6e-4;
    let (sp, rep) = CubicSpline::fit_recording(&noisy, 3, &FitOptions::with_tolerance(tol)).unwrap();
    // sample by sample: the triangle inequality bound
    let (mut max_paired, mut max_noise, mut sq_noise) = (0.0f64, 0.0f64, 0.0);
    for (k, &s) in rep.sample_s.iter().enumerate() {
        let (q, _, _) = eval(&sp, s);
        for j in 0..3 {
            max_paired = max_paired.max((q[j] - clean[k * 3 + j]).abs());
            let noise = noisy[k * 3 + j] - clean[k * 3 + j];
            max_noise = max_noise.max(noise.abs());
            sq_noise += noise * noise;
        }
    }
    assert!(max_paired <= tol + max_noise, "{max_paired} > {tol} + {max_noise}");
    // geometrically: the fitted curve lies nearer the clean curve than the samples do (a
    // least-squares fit averages the noise across the path; along the path, a sample's
    // parameter carries its noise, so the paired error above cannot show this)
    let (mut sq_geo, mut max_geo) = (0.0, 0.0f64);
    let grid = 1500;
    for k in 0..=grid {
        let (q, _, _) = eval(&sp, k as f64 / grid as f64);
        let d = distance_to_polyline(&q, &clean, 3);
        sq_geo += d * d;
        max_geo = max_geo.max(d);
    }
    let rms_geo = (sq_geo / (grid + 1) as f64).sqrt();
    // noise distance from the curve: 3 joints' noise, minus its tangential part (2 of 3 dims)
    let rms_noise_normal = (sq_noise / 3000.0 * 2.0 / 3.0).sqrt();
    println!("fit to clean curve: rms {rms_geo:.3e}, max {max_geo:.3e}; noise normal rms {rms_noise_normal:.3e}");
    assert!(max_geo <= tol, "max distance {max_geo}");
    assert!(rms_geo < 0.5 * rms_noise_normal, "rms distance {rms_geo} vs noise {rms_noise_normal}");
    let jumps = c2_jumps(&sp);
    assert!(jumps.iter().all(|&x| x < 1e-10), "fit not C2: {jumps:?}");
}

#[test]
fn tighter_tolerance_takes_more_knots() {
    let (noisy, _) = recording(1e-4, 13);
    let mut last = 0;
    for tol in [1e-2, 3e-3, 1e-3, 6e-4] {
        let (_, rep) = CubicSpline::fit_recording(&noisy, 3, &FitOptions::with_tolerance(tol)).unwrap();
        println!("tol {tol:.0e}: {} knots, max dev {:.3e}", rep.knots, rep.max_deviation);
        assert!(rep.knots > last, "tol {tol}: {} knots, not more than {last}", rep.knots);
        last = rep.knots;
    }
}

#[test]
fn tolerance_below_the_noise_ends_with_the_best_deviation_reached() {
    let (noisy, _) = recording(1e-4, 14);
    let opts = FitOptions::with_tolerance(1e-5);
    let e = CubicSpline::fit_recording(&noisy, 3, &opts).unwrap_err();
    let PathError::ToleranceNotMet { achieved, tolerance, knots, .. } = e else { panic!("{e:?}") };
    assert_eq!(tolerance, 1e-5);
    // Gaussian noise of σ = 1e-4 over 9000 values has a max near 4σ: no spline can reach 1e-5
    assert!(achieved > 1e-4, "achieved {achieved}");
    assert!(knots <= 3000 / 8 + 1);
    // best effort hands over that same fit
    let (sp, rep) = CubicSpline::fit_recording(&noisy, 3, &FitOptions { best_effort: true, ..opts }).unwrap();
    assert!(!rep.tolerance_met);
    assert_eq!((rep.max_deviation, rep.knots), (achieved, knots));
    assert_eq!(sp.breaks().len(), knots);
}

#[test]
fn duplicated_samples_do_not_break_the_fit() {
    // a logger running faster than the sensor writes every value twice: zero-length steps
    let (noisy, _) = recording(1e-4, 17);
    let doubled: Vec<f64> = noisy.chunks_exact(3).flat_map(|row| [row, row].concat()).collect();
    let (sp, rep) = CubicSpline::fit_recording(&doubled, 3, &FitOptions::with_tolerance(1e-3)).unwrap();
    assert!(rep.tolerance_met && rep.samples == 6000);
    for (k, &s) in rep.sample_s.iter().enumerate() {
        let (q, _, _) = eval(&sp, s);
        assert!((0..3).all(|j| (q[j] - doubled[k * 3 + j]).abs() <= 1e-3), "sample {k}");
    }
}

#[test]
fn noise_estimate_in_the_report_matches_the_noise_added() {
    let (mut noisy, _) = recording(2e-4, 18);
    // a long noise-free hold at the end (exact repeats, ~35 % of all rows): counted as noise,
    // its zero second differences would pull the median estimate ~45 % low
    let last = noisy[noisy.len() - 3..].to_vec();
    (0..1600).for_each(|_| noisy.extend_from_slice(&last));
    let (_, rep) = CubicSpline::fit_recording(&noisy, 3, &FitOptions::with_tolerance(2e-3)).unwrap();
    // the MAD estimate from ~2750 (correlated) second differences scatters by a few percent
    for (j, &sigma) in rep.noise_std.iter().enumerate() {
        assert!((sigma / 2e-4 - 1.0).abs() < 0.1, "joint {j}: {sigma}");
    }
}

#[test]
fn absurdly_large_values_give_an_answer_or_an_error_never_a_panic() {
    let w: Vec<f64> = (0..12).map(|k| if k % 2 == 0 { 1e200 * k as f64 } else { -1e300 }).collect();
    if let Ok(sp) = CubicSpline::through_waypoints(&w, 2, &SplineOptions::default()) {
        assert!(sp.coeffs().iter().all(|c| c.is_finite()));
    }
    let big: Vec<f64> = (0..400).map(|k| 1e300 * ((k * 7919) % 13) as f64).collect();
    if let Ok((sp, rep)) =
        CubicSpline::fit_recording(&big, 2, &FitOptions { best_effort: true, ..FitOptions::default() })
    {
        assert!(rep.max_deviation.is_finite() && sp.coeffs().iter().all(|c| c.is_finite()), "{rep:?}");
    }
    let _ = Line::new(&[f64::MAX, 0.0], &[-f64::MAX, 0.0]);
}

#[test]
fn knot_cap_is_respected() {
    let (noisy, _) = recording(1e-4, 15);
    let opts = FitOptions { tolerance: 1e-4, max_knots: 12, best_effort: true, ..FitOptions::default() };
    let (_, rep) = CubicSpline::fit_recording(&noisy, 3, &opts).unwrap();
    assert!(rep.knots <= 12 && !rep.tolerance_met);
}

#[test]
fn clean_samples_of_a_cubic_are_fitted_exactly_with_one_segment() {
    // a straight-line recording with a varying speed: any cubic spline contains it
    let samples: Vec<f64> = (0..100)
        .flat_map(|k| {
            let u = (k as f64 / 99.0).powi(2);
            [0.1 + 0.5 * u, -0.3 * u]
        })
        .collect();
    let opts = FitOptions { tolerance: 1e-12, initial_segments: 1, noise_deadband: 0.0, ..FitOptions::default() };
    let (sp, rep) = CubicSpline::fit_recording(&samples, 2, &opts).unwrap();
    assert_eq!((rep.knots, rep.iterations), (2, 1));
    assert!(rep.max_deviation < 1e-14);
    assert_eq!(sp.segments(), 1);
}

#[test]
fn bad_recordings_return_the_right_error() {
    let (noisy, _) = recording(1e-4, 16);
    let fit = |data: &[f64], dof, opts: FitOptions| CubicSpline::fit_recording(data, dof, &opts).unwrap_err();
    for tol in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        assert!(matches!(fit(&noisy, 3, FitOptions::with_tolerance(tol)), PathError::BadTolerance { .. }), "{tol}");
    }
    let d = FitOptions::default;
    assert!(matches!(
        fit(&noisy, 3, FitOptions { min_samples_per_segment: 3, ..d() }),
        PathError::BadOption { name: "min_samples_per_segment", .. }
    ));
    assert!(matches!(
        fit(&noisy, 3, FitOptions { max_knots: 1, ..d() }),
        PathError::BadOption { name: "max_knots", .. }
    ));
    assert!(matches!(
        fit(&noisy, 3, FitOptions { initial_segments: 0, ..d() }),
        PathError::BadOption { name: "initial_segments", .. }
    ));
    for deadband in [-1.0, f64::NAN] {
        let e = fit(&noisy, 3, FitOptions { noise_deadband: deadband, ..d() });
        assert!(matches!(e, PathError::BadOption { name: "noise_deadband", .. }), "{e}");
    }
    assert_eq!(fit(&noisy[..9], 3, d()), PathError::TooFewWaypoints { got: 3, need: 4 });
    assert_eq!(fit(&noisy[..10], 3, d()), PathError::RaggedData { len: 10, dof: 3 });
    assert_eq!(fit(&noisy, 0, d()), PathError::ZeroDof);
    assert_eq!(fit(&[0.25; 300], 3, d()), PathError::NoMotion { samples: 100 });
    // a robot standing still, recorded with noise: nothing but noise to fit
    let mut rng = Rng(19);
    let standing: Vec<f64> = (0..3000).map(|k| [0.1, -0.2, 0.3][k % 3] + 1e-4 * rng.normal()).collect();
    assert_eq!(fit(&standing, 3, d()), PathError::NoMotion { samples: 1000 });
    let mut bad = noisy.clone();
    bad[1234 * 3 + 1] = f64::NAN;
    assert_eq!(fit(&bad, 3, d()), PathError::NonFinite { row: 1234, joint: 1 });
    // moves only between two values: too few distinct parameters for a cubic
    let two: Vec<f64> = (0..50).map(|k| if k < 25 { 0.0 } else { 1.0 }).collect();
    assert!(matches!(
        fit(&two, 1, FitOptions { noise_deadband: 0.0, ..d() }),
        PathError::TooFewWaypoints { got: 2, .. }
    ));
}

// ---------------------------------------------------------------- the bundled IRB140 recording

fn read_csv(path: &std::path::Path) -> (Vec<String>, Vec<f64>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header = lines.next().expect("header").split(',').map(str::to_owned).collect();
    let values = lines
        .flat_map(|l| l.split(',').map(|v| v.trim().parse::<f64>().expect("number")).collect::<Vec<_>>())
        .collect();
    (header, values)
}

#[test]
fn bundled_irb140_recording_fits_within_a_milliradian() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/irb140_path.csv");
    let (header, samples) = read_csv(&path);
    assert_eq!(header, ["q1", "q2", "q3", "q4", "q5", "q6"]);
    let tol = 1e-3;
    let (sp, rep) = CubicSpline::fit_recording(&samples, 6, &FitOptions::with_tolerance(tol)).unwrap();
    println!(
        "examples/irb140_path.csv: {} samples, tol {tol} rad -> {} knots, max dev {:.3e} rad (sample {}, q{}), rms {:.3e} rad, {} rounds",
        rep.samples, rep.knots, rep.max_deviation, rep.worst_sample, rep.worst_joint + 1, rep.rms_deviation, rep.iterations
    );
    assert_eq!(rep.samples * 6, samples.len());
    assert!(rep.tolerance_met && rep.max_deviation <= tol);
    // the spline is far smaller than the recording (the point of §4.2) and C2
    assert!(rep.knots * 10 < rep.samples, "{} knots for {} samples", rep.knots, rep.samples);
    let jumps = c2_jumps(&sp);
    assert!(jumps.iter().all(|&x| x < 1e-10), "{jumps:?}");
    // an independent check of the reported deviation at the worst sample
    let (q, _, _) = eval(&sp, rep.sample_s[rep.worst_sample]);
    let e = (q[rep.worst_joint] - samples[rep.worst_sample * 6 + rep.worst_joint]).abs();
    assert_eq!(e, rep.max_deviation);
    // the recording was made with σ = 1e-4 rad of noise on every joint
    assert!(rep.noise_std.iter().all(|&sigma| (sigma / 1e-4 - 1.0).abs() < 0.1), "{:?}", rep.noise_std);
}

#[test]
fn bundled_irb140_recording_trades_knots_for_deviation() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/irb140_path.csv");
    let (_, samples) = read_csv(&path);
    let mut last = 0;
    for tol in [1e-2, 3e-3, 1e-3, 6e-4] {
        let (_, rep) = CubicSpline::fit_recording(&samples, 6, &FitOptions::with_tolerance(tol)).unwrap();
        println!(
            "irb140 tol {tol:.0e} rad: {} knots, max dev {:.2e} rad, rms {:.2e} rad",
            rep.knots, rep.max_deviation, rep.rms_deviation
        );
        assert!(rep.knots > last, "tol {tol}: {} knots, not more than {last}", rep.knots);
        last = rep.knots;
    }
    // 2σ is below what any fit of 54 000 noisy values can reach
    let e = CubicSpline::fit_recording(&samples, 6, &FitOptions::with_tolerance(2e-4)).unwrap_err();
    println!("irb140 tol 2e-4 rad: {e}");
    assert!(matches!(e, PathError::ToleranceNotMet { achieved, .. } if achieved > 2e-4));
}
