//! Writes a [`Solution`] and its path and model as a plan file (docs/plan-format.md), the
//! contract between the planner and a robot driver; `pvc_core::plan::Plan` reads it back.
//!
//! The layout's constants live once, in [`pvc_core::plan::format`]. The bytes written are
//! parsed back by the loader before they are returned, so a writer bug or an invalid
//! solution is an error here, never a file that a driver refuses later.
//!
//! Paths are written exactly as piecewise cubics: a [`CubicSpline`] as it is, a [`Line`] as
//! one segment `q0 + s (q1 − q0)` (the same polynomial; evaluation rounds differently by an
//! ulp or so). A path given here must be the problem's path: both are evaluated at every
//! grid point and must agree to 1e-12 relative, so a plan never carries another path than the
//! one its profile was solved for.

use pvc_core::path::PathEval;
use pvc_core::plan::format::{self, offset, ModelKind, HEADER_LEN, MAGIC, VERSION};
use pvc_core::plan::{Plan, PlanError};
use pvc_core::MAX_DOF;

use crate::models::{AccelerationLimits, JointModels};
use crate::path::{CubicSpline, Line};
use crate::{Problem, Solution};

/// The path to write, in a form that has an exact piecewise-cubic image.
#[derive(Clone, Copy, Debug)]
pub enum PlanPath<'a> {
    /// A spline: breaks and coefficients written as they are.
    Spline(&'a CubicSpline),
    /// A straight line over `s ∈ [0, 1]`: one cubic segment.
    Line(&'a Line),
}

/// The model and limits the online side needs (the PVC's bounds and the feed-forward).
#[derive(Clone, Copy, Debug)]
pub enum PlanModel<'a> {
    /// The thesis's joint models with input limits.
    JointModels(&'a JointModels),
    /// A double integrator per joint with acceleration limits.
    JointAcceleration(&'a AccelerationLimits),
}

/// Why a plan could not be written.
#[derive(Debug, thiserror::Error)]
pub enum PlanWriteError {
    /// Path, model and solution disagree on the number of joints, or it exceeds the format's.
    #[error("plan: {what} has {got} joints, expected {expected} (at most {MAX_DOF})")]
    Dof {
        /// What disagrees.
        what: &'static str,
        /// Its joint count.
        got: usize,
        /// The path's.
        expected: usize,
    },
    /// The path given is not the problem's path.
    #[error("plan: the path given differs from the problem's path at s = {s}, q{joint}: {given} rad vs {problem} rad")]
    NotTheProblemPath {
        /// Path parameter of the first difference.
        s: f64,
        /// Joint, 1-based.
        joint: usize,
        /// The given path's value (rad).
        given: f64,
        /// The problem's value (rad).
        problem: f64,
    },
    /// A count beyond the format's limit (docs/plan-format.md).
    #[error("plan: {what} = {got} exceeds the format's limit of {limit}")]
    TooLarge {
        /// What is too large.
        what: &'static str,
        /// Its count.
        got: usize,
        /// The limit.
        limit: u32,
    },
    /// The solution and path make no valid plan (a non-finite value, ranges that differ).
    #[error("plan: the solution does not make a valid plan: {0}")]
    Invalid(PlanError),
}

/// Sizes and owned arrays of the path block.
struct PathBlock {
    breaks: Vec<f64>,
    coeffs: Vec<f64>,
    dof: usize,
}

impl PlanPath<'_> {
    fn block(&self) -> PathBlock {
        match *self {
            Self::Spline(sp) => PathBlock { breaks: sp.breaks().to_vec(), coeffs: sp.coeffs().to_vec(), dof: sp.dof() },
            Self::Line(line) => {
                let coeffs =
                    line.start().iter().zip(line.direction()).flat_map(|(&q0, &d)| [q0, d, 0.0, 0.0]).collect();
                PathBlock { breaks: vec![0.0, 1.0], coeffs, dof: line.dof() }
            }
        }
    }
}

impl PlanModel<'_> {
    fn kind(&self) -> ModelKind {
        match self {
            Self::JointModels(_) => ModelKind::JointModels,
            Self::JointAcceleration(_) => ModelKind::JointAcceleration,
        }
    }

    fn arrays(&self) -> Vec<&[f64]> {
        match self {
            Self::JointModels(m) => vec![&m.k, &m.t, &m.u_min, &m.u_max],
            Self::JointAcceleration(a) => vec![&a.qdd_min, &a.qdd_max],
        }
    }
}

/// The plan file's bytes for `solution`, solved on `problem`, whose path is `path` and
/// whose model (the one the online side uses for its bounds and feed-forward) is `model`.
pub fn write_plan(
    solution: &Solution,
    problem: &Problem,
    path: PlanPath<'_>,
    model: PlanModel<'_>,
) -> Result<Vec<u8>, PlanWriteError> {
    let block = path.block();
    let n = block.dof;
    let model_dof = model.arrays().iter().map(|a| a.len()).max().unwrap_or(0);
    for (what, got) in
        [("the problem's path", problem.path().dof()), ("the solution", solution.dof), ("the model", model_dof)]
    {
        if got != n || n == 0 || n > MAX_DOF {
            return Err(PlanWriteError::Dof { what, got, expected: n });
        }
    }
    same_path(&block, problem, &solution.s)?;
    let segments = block.breaks.len() - 1;
    let points = solution.s.len();
    for (what, got, limit) in
        [("path segments", segments, format::MAX_SEGMENTS), ("profile points", points, format::MAX_PROFILE_POINTS)]
    {
        if got > limit as usize {
            return Err(PlanWriteError::TooLarge { what, got, limit });
        }
    }
    let mut payload = Vec::with_capacity(8 * (block.breaks.len() + block.coeffs.len() + 3 * points + 4 * n));
    let arrays = [&block.breaks[..], &block.coeffs, &solution.s, &solution.v1, &solution.v2];
    for a in arrays.into_iter().chain(model.arrays()) {
        payload.extend(a.iter().flat_map(|x| x.to_le_bytes()));
    }
    let mut bytes = header(n, segments, points, model.kind(), solution, &payload);
    bytes.extend_from_slice(&payload);
    Plan::parse(&bytes).map_err(PlanWriteError::Invalid)?;
    Ok(bytes)
}

fn header(n: usize, segments: usize, points: usize, kind: ModelKind, sol: &Solution, payload: &[u8]) -> Vec<u8> {
    let mut h = vec![0u8; HEADER_LEN];
    let put = |h: &mut Vec<u8>, at: usize, b: &[u8]| h[at..at + b.len()].copy_from_slice(b);
    // counts were checked against limits far below u32::MAX
    let u32_of = |x: usize| u32::try_from(x).unwrap_or(u32::MAX);
    put(&mut h, offset::MAGIC, &MAGIC);
    put(&mut h, offset::VERSION, &VERSION.to_le_bytes());
    put(&mut h, offset::HEADER_LEN, &(HEADER_LEN as u16).to_le_bytes());
    put(&mut h, offset::DOF, &u32_of(n).to_le_bytes());
    put(&mut h, offset::SEGMENTS, &u32_of(segments).to_le_bytes());
    put(&mut h, offset::PROFILE_POINTS, &u32_of(points).to_le_bytes());
    put(&mut h, offset::MODEL_KIND, &kind.code().to_le_bytes());
    put(&mut h, offset::TRAVERSAL_TIME, &sol.traversal_time.to_le_bytes());
    put(&mut h, offset::TIME_OPTIMAL, &sol.time_optimal.to_le_bytes());
    put(&mut h, offset::PAYLOAD_LEN, &(payload.len() as u64).to_le_bytes());
    put(&mut h, offset::PAYLOAD_CRC, &format::crc32(payload).to_le_bytes());
    let crc = format::crc32(&h[..offset::HEADER_CRC]);
    put(&mut h, offset::HEADER_CRC, &crc.to_le_bytes());
    h
}

/// The written path against the problem's at every grid point (1e-12 relative).
fn same_path(block: &PathBlock, problem: &Problem, grid: &[f64]) -> Result<(), PlanWriteError> {
    let n = block.dof;
    let written = pvc_core::path::CubicSplineRef::new(&block.breaks, &block.coeffs, n).map_err(|_| {
        let rule = "a valid spline layout";
        PlanWriteError::Invalid(PlanError::Value { array: "breaks", index: 0, value: block.breaks[0], rule })
    })?;
    let (mut q, mut dq, mut ddq) = ([0.0; MAX_DOF], [0.0; MAX_DOF], [0.0; MAX_DOF]);
    let (mut p, mut dp, mut ddp) = ([0.0; MAX_DOF], [0.0; MAX_DOF], [0.0; MAX_DOF]);
    for &s in grid {
        written.eval(s, &mut q[..n], &mut dq[..n], &mut ddq[..n]);
        problem.path().eval(s, &mut p[..n], &mut dp[..n], &mut ddp[..n]);
        for j in 0..n {
            let tol = 1e-12 * (1.0 + p[j].abs());
            if (q[j] - p[j]).abs() > tol || q[j].is_nan() != p[j].is_nan() {
                return Err(PlanWriteError::NotTheProblemPath { s, joint: j + 1, given: q[j], problem: p[j] });
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use std::sync::Arc;

    use pvc_core::plan::PlanModel as ReadModel;

    use super::*;
    use crate::{solve, SolveSettings};

    fn line_problem(line: &Line, limits: &AccelerationLimits) -> (Problem, Solution) {
        let problem = Problem::new(Arc::new(line.clone())).with(limits.clone());
        let solution = solve(&problem, &SolveSettings { intervals: 20, ..SolveSettings::default() }).unwrap();
        (problem, solution)
    }

    #[test]
    fn a_line_is_written_as_one_cubic_segment_and_reads_back() {
        let line = Line::new(&[0.1, -0.3], &[0.7, 0.2]).unwrap();
        let limits = AccelerationLimits::symmetric(vec![2.0, 1.0]).unwrap();
        let (problem, solution) = line_problem(&line, &limits);
        let bytes =
            write_plan(&solution, &problem, PlanPath::Line(&line), PlanModel::JointAcceleration(&limits)).unwrap();
        let plan = Plan::parse(&bytes).unwrap();
        let mut storage = vec![0.0; plan.storage_len()];
        let view = plan.decode(&mut storage).unwrap();
        assert_eq!(view.path.breaks(), &[0.0, 1.0]);
        assert_eq!(view.path.coeffs(), &[0.1, 0.6, 0.0, 0.0, -0.3, 0.5, 0.0, 0.0]);
        assert_eq!(view.profile.tables().1, &solution.v1[..]);
        assert_eq!(view.summary.traversal_time, solution.traversal_time);
        assert_eq!(view.model, ReadModel::JointAcceleration { qdd_min: &[-2.0, -1.0], qdd_max: &[2.0, 1.0] });
    }

    #[test]
    fn a_path_other_than_the_problems_is_refused_naming_the_joint() {
        let line = Line::new(&[0.1, -0.3], &[0.7, 0.2]).unwrap();
        let other = Line::new(&[0.1, -0.3], &[0.7, 0.25]).unwrap();
        let limits = AccelerationLimits::symmetric(vec![2.0, 1.0]).unwrap();
        let (problem, solution) = line_problem(&line, &limits);
        let err = write_plan(&solution, &problem, PlanPath::Line(&other), PlanModel::JointAcceleration(&limits));
        match err {
            Err(PlanWriteError::NotTheProblemPath { joint: 2, .. }) => {}
            other => panic!("expected a path mismatch at q2, got {other:?}"),
        }
        let three = AccelerationLimits::symmetric(vec![2.0, 1.0, 1.0]).unwrap();
        let err =
            write_plan(&solution, &problem, PlanPath::Line(&line), PlanModel::JointAcceleration(&three)).unwrap_err();
        assert_eq!(err.to_string(), "plan: the model has 3 joints, expected 2 (at most 12)");
    }
}
