//! The follower on a plan whose optimum is known in closed form (a line, double integrators
//! with acceleration limits: `σ̈ = ±A`, `T = 2/√A`): it reaches the end in `T`; a speed
//! override 1 → 0.3 → 1 keeps `q̈_ref` within the limits and `q̇_ref` consistent with `q_ref`
//! by finite differences; pause and resume; fault stops on NaN, stale and jumping
//! measurements brake along the path within the limits and wait for `resume`; a start from a
//! moving state reaches the end.

// Joint-indexed loops over several parallel arrays read like the equations.
#![allow(clippy::needless_range_loop)]

use pvc_core::follower::{Follower, FollowerSettings, FollowerState, Measurement, MeasurementIssue, Setpoint};
use pvc_core::path::PathEval;
use pvc_core::plan::{Plan, PlanView};
use pvc_core::pvc::Reason;

#[path = "common/plan_bytes.rs"]
mod plan_bytes;

const H: f64 = 0.004;
const A: [f64; 2] = [2.0, 3.0];

fn plan_bytes() -> Vec<u8> {
    plan_bytes::encode(&plan_bytes::line_plan(&[0.1, -0.2], &[0.5, 1.0], &A, 201))
}

fn with_view<R>(f: impl FnOnce(PlanView<'_>) -> R) -> R {
    let bytes = plan_bytes();
    let plan = Plan::parse(&bytes).unwrap();
    let mut storage = vec![0.0; plan.storage_len()];
    f(plan.decode(&mut storage).unwrap())
}

/// A perfect robot: measures exactly the last setpoint.
struct Robot {
    q: [f64; 2],
    qd: [f64; 2],
}

impl Robot {
    fn at_start() -> Self {
        Self { q: [0.1, -0.2], qd: [0.0; 2] }
    }
    fn measure(&self) -> Measurement<'_> {
        Measurement { q: &self.q, qd: &self.qd, age: 0.0 }
    }
    fn follow(&mut self, sp: &Setpoint) {
        self.q.copy_from_slice(&sp.q_ref[..2]);
        self.qd.copy_from_slice(&sp.qd_ref[..2]);
    }
}

/// `q̈_ref` within the limits (rounding allowed) and every setpoint on the path at `σ`.
fn check_setpoint(view: &PlanView<'_>, sp: &Setpoint, k: usize) {
    for j in 0..2 {
        assert!(sp.qdd_ref[j].abs() <= A[j] * (1.0 + 1e-9), "period {k}: q̈_ref{} = {}", j + 1, sp.qdd_ref[j]);
        assert!(sp.input[j] == sp.qdd_ref[j] || (sp.input[j] - sp.qdd_ref[j]).abs() < 1e-12);
    }
    let (mut q, mut dq, mut ddq) = ([0.0; 2], [0.0; 2], [0.0; 2]);
    view.path.eval(sp.pvc.sigma, &mut q, &mut dq, &mut ddq);
    assert_eq!(&sp.q_ref[..2], &q, "period {k}: off the path");
}

#[test]
fn a_nominal_run_reaches_the_end_in_the_optimal_time() {
    with_view(|view| {
        let t_star = view.summary.traversal_time;
        let mut f = Follower::new(view, FollowerSettings::default()).unwrap();
        let mut robot = Robot::at_start();
        let mut k = 0;
        while f.state() != FollowerState::Finished && k < 10_000 {
            let sp = f.step(&robot.measure());
            check_setpoint(f.plan(), &sp, k);
            robot.follow(&sp);
            k += 1;
        }
        assert_eq!(f.state(), FollowerState::Finished);
        assert!((k as f64 * H - t_star).abs() <= 2.0 * H, "T = {} s vs T* = {t_star} s", k as f64 * H);
        assert_eq!(f.pvc().sigma(), 1.0);
    });
}

#[test]
fn a_speed_override_keeps_the_setpoint_within_the_limits_and_consistent() {
    with_view(|view| {
        let mut f = Follower::new(view, FollowerSettings::default()).unwrap();
        let mut robot = Robot::at_start();
        let mut prev: Option<Setpoint> = None;
        let mut k = 0;
        let mut min_scale = 1.0f64;
        while f.state() != FollowerState::Finished && k < 20_000 {
            match k {
                100 => f.set_speed_override(0.3),
                500 => f.set_speed_override(1.0),
                _ => {}
            }
            let sp = f.step(&robot.measure());
            check_setpoint(f.plan(), &sp, k);
            if let Some(p) = prev {
                // constant σ̈ over a period: q(t+h) − q(t) = h (q̇(t) + q̇(t+h))/2 up to f'' terms
                // (zero on a line), so the trapezoid is exact to rounding
                for j in 0..2 {
                    let fd = (sp.q_ref[j] - p.q_ref[j]) / H;
                    let trapezoid = 0.5 * (sp.qd_ref[j] + p.qd_ref[j]);
                    assert!((fd - trapezoid).abs() < 1e-9, "period {k}: q{} Δq/h = {fd}, trapezoid {trapezoid}", j + 1);
                    let dd = (sp.qd_ref[j] - p.qd_ref[j]) / H;
                    assert!((dd - p.qdd_ref[j]).abs() < 1e-9, "period {k}: Δq̇/h = {dd} vs q̈_ref {}", p.qdd_ref[j]);
                }
            }
            min_scale = min_scale.min(sp.speed_scale);
            robot.follow(&sp);
            prev = Some(sp);
            k += 1;
        }
        assert_eq!(
            f.state(),
            FollowerState::Finished,
            "σ = {}, σ̇ = {}, {:?}",
            f.pvc().sigma(),
            f.pvc().sigma_dot(),
            prev.map(|p| p.pvc)
        );
        assert!((min_scale - 0.3).abs() < 1e-12, "the scale reached {min_scale}");
    });
}

#[test]
fn an_override_set_before_the_start_leaves_the_rest_point_and_takes_longer() {
    with_view(|view| {
        let t_star = view.summary.traversal_time;
        let mut f = Follower::new(view, FollowerSettings::default()).unwrap();
        f.set_speed_override(0.5);
        let mut robot = Robot::at_start();
        let mut k = 0;
        while f.state() != FollowerState::Finished {
            let sp = f.step(&robot.measure());
            check_setpoint(f.plan(), &sp, k);
            robot.follow(&sp);
            k += 1;
            assert!(k < 10_000, "stuck at σ = {}", f.pvc().sigma());
        }
        // every speed halved: twice the time, less what the first 0.25 s (κ ramping from 1 to
        // 0.5 at 2/s) gain by being faster, to a period
        let t = k as f64 * H;
        assert!(t <= 2.0 * t_star + H && t >= 2.0 * t_star - 0.25, "T = {t} s vs 2 T* = {} s", 2.0 * t_star);
    });
}

#[test]
fn pause_brakes_to_rest_on_the_path_and_resume_finishes() {
    with_view(|view| {
        let mut f = Follower::new(view, FollowerSettings::default()).unwrap();
        let mut robot = Robot::at_start();
        for _ in 0..60 {
            let sp = f.step(&robot.measure());
            robot.follow(&sp);
        }
        f.pause();
        let mut k = 0;
        while f.state() != FollowerState::Paused {
            let sp = f.step(&robot.measure());
            check_setpoint(f.plan(), &sp, k);
            robot.follow(&sp);
            k += 1;
            assert!(k < 1000, "not paused after {k} periods");
        }
        let sigma = f.pvc().sigma();
        for _ in 0..100 {
            let sp = f.step(&robot.measure());
            assert_eq!((sp.pvc.sigma, sp.qd_ref[0], sp.reason()), (sigma, 0.0, Reason::Paused));
        }
        f.resume();
        let mut k = 0;
        while f.state() != FollowerState::Finished {
            let sp = f.step(&robot.measure());
            check_setpoint(f.plan(), &sp, k);
            robot.follow(&sp);
            k += 1;
            assert!(k < 10_000);
        }
    });
}

/// Runs 60 good periods (0.24 s of T* = 1.15 s), then `bad` measurements: the follower must brake within the limits
/// to a fault stop, stay there, and finish after `resume` with good measurements.
fn fault_then_resume(bad: impl Fn(&Robot, &mut [f64; 2], &mut [f64; 2]) -> f64, expect: fn(MeasurementIssue) -> bool) {
    with_view(|view| {
        let mut f = Follower::new(view, FollowerSettings::default()).unwrap();
        let mut robot = Robot::at_start();
        for _ in 0..60 {
            let sp = f.step(&robot.measure());
            robot.follow(&sp);
        }
        let mut k = 0;
        let mut last_speed = f.pvc().sigma_dot();
        let mut refused = false;
        loop {
            let (mut q, mut qd) = (robot.q, robot.qd);
            let age = bad(&robot, &mut q, &mut qd);
            let sp = f.step(&Measurement { q: &q, qd: &qd, age });
            // a bad measurement may pass the checks for a while (a frozen one, until it is
            // far from the reference); from the first refusal on, every one is refused
            if sp.issue.is_none() && !refused {
                assert!(k < 1000, "never refused");
                robot.follow(&sp);
                last_speed = f.pvc().sigma_dot();
                k += 1;
                continue;
            }
            refused = true;
            assert!(sp.issue.is_some_and(expect), "period {k}: {:?}", sp.issue);
            check_setpoint(f.plan(), &sp, k);
            assert!(
                sp.pvc.sigma_ddot <= 0.0 && f.pvc().sigma_dot() <= last_speed,
                "period {k}: accelerated in a fault"
            );
            last_speed = f.pvc().sigma_dot();
            robot.follow(&sp);
            k += 1;
            if f.state() == FollowerState::FaultStopped {
                break;
            }
            assert_eq!(f.state(), FollowerState::FaultStopping);
            assert!(k < 1000, "no fault stop after {k} periods");
        }
        // good measurements again: still stopped until told
        for _ in 0..50 {
            let sp = f.step(&robot.measure());
            assert_eq!((sp.reason(), sp.qd_ref[0]), (Reason::FaultStop, 0.0));
        }
        f.resume();
        let mut k = 0;
        while f.state() != FollowerState::Finished {
            let sp = f.step(&robot.measure());
            check_setpoint(f.plan(), &sp, k);
            robot.follow(&sp);
            k += 1;
            assert!(k < 10_000);
        }
    });
}

#[test]
fn a_nan_measurement_leads_to_a_fault_stop_along_the_path() {
    fault_then_resume(
        |_, _, qd| {
            qd[1] = f64::NAN;
            0.0
        },
        |i| i == MeasurementIssue::NonFinite { joint: 1 },
    );
}

#[test]
fn an_infinite_measurement_leads_to_a_fault_stop_along_the_path() {
    fault_then_resume(
        |_, q, _| {
            q[0] = f64::INFINITY;
            0.0
        },
        |i| i == MeasurementIssue::NonFinite { joint: 0 },
    );
}

#[test]
fn a_frozen_measurement_that_arrives_on_time_leads_to_a_fault_stop_along_the_path() {
    let frozen = std::cell::Cell::new(None::<[f64; 2]>);
    fault_then_resume(
        |robot, q, qd| {
            let held = *frozen.get().get_or_insert(robot.q);
            frozen.set(Some(held));
            *q = held;
            *qd = [0.0; 2];
            0.0
        },
        // on time and without a jump: refused once the reference has moved 0.1 rad away
        |i| matches!(i, MeasurementIssue::TrackingError { .. }),
    );
}

#[test]
fn a_stale_measurement_leads_to_a_fault_stop_along_the_path() {
    fault_then_resume(|_, _, _| 0.1, |i| matches!(i, MeasurementIssue::Stale { .. }));
}

#[test]
fn a_jumping_measurement_leads_to_a_fault_stop_along_the_path() {
    fault_then_resume(
        |robot, q, _| {
            q[0] = robot.q[0] + 0.5;
            0.0
        },
        |i| i == MeasurementIssue::Jump { joint: 0 },
    );
}

#[test]
fn a_start_from_a_moving_state_reaches_the_end() {
    with_view(|view| {
        let (_, v1, _) = view.profile.tables();
        let v1_mid = v1[60]; // s = 0.3
        let mut f = Follower::new(view, FollowerSettings::default()).unwrap();
        f.start_at(0.3, 0.5 * v1_mid);
        let (mut q, mut dq, mut ddq) = ([0.0; 2], [0.0; 2], [0.0; 2]);
        f.plan().path.eval(0.3, &mut q, &mut dq, &mut ddq);
        let mut robot = Robot { q, qd: dq.map(|d| d * 0.5 * v1_mid) };
        let mut k = 0;
        let mut first = None;
        while f.state() != FollowerState::Finished {
            let sp = f.step(&robot.measure());
            first.get_or_insert(sp);
            check_setpoint(f.plan(), &sp, k);
            robot.follow(&sp);
            k += 1;
            assert!(k < 10_000);
        }
        let first = first.unwrap();
        // the first setpoint continues the given state: σ = 0.3, σ̇ = v1/2
        assert_eq!((first.pvc.sigma, first.pvc.sigma_dot), (0.3, 0.5 * v1_mid));
    });
}
