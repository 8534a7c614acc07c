//! The names users type and read for pvc-opt's enums (problem files, Python, JSON, MCAP),
//! each once and equal to their serde names: `as_str` / `Display`, `FromStr`, `NAMES`.

use std::fmt;

use pvc_core::enum_names as names;
pub use pvc_core::names::UnknownName;

use crate::path::{Boundary, Parametrisation};
use crate::rows::RowKind;
use crate::solve::Discretisation;
use crate::{Backend, BackendUsed, RefinementOutcome, SolveStatus};

names!(Backend, "backend", Auto => "auto", Socp => "socp", Reachability => "reachability");
names!(Discretisation, "discretisation", FirstOrder => "first_order", SecondOrder => "second_order");
names!(BackendUsed, "backend", Socp => "socp", Scp => "scp", Reachability => "reachability");
names!(RowKind, "row kind",
    Input => "input",
    Velocity => "velocity",
    Acceleration => "acceleration",
    Position => "position",
    Other => "other",
    ToolSpeed => "tool_speed",
    ToolAcceleration => "tool_acceleration",
    User => "user",
);
names!(SolveStatus, "solve status",
    Unsolved => "unsolved",
    Solved => "solved",
    PrimalInfeasible => "primal_infeasible",
    DualInfeasible => "dual_infeasible",
    AlmostSolved => "almost_solved",
    AlmostPrimalInfeasible => "almost_primal_infeasible",
    AlmostDualInfeasible => "almost_dual_infeasible",
    MaxIterations => "max_iterations",
    MaxTime => "max_time",
    NumericalError => "numerical_error",
    InsufficientProgress => "insufficient_progress",
    CallbackTerminated => "callback_terminated",
    RefinementTargetMissed => "refinement_target_missed",
    OptimalityNotProven => "optimality_not_proven",
);

names!(Parametrisation, "parametrisation", ChordLength => "chord_length", Uniform => "uniform");

impl Boundary {
    /// The names of the end conditions: `not_a_knot`, `natural`, `clamped` (slopes given
    /// separately, zero when absent).
    pub const NAMES: &'static [&'static str] = &["not_a_knot", "natural", "clamped"];

    /// The end condition `name` for `dof` joints, with the clamped slopes `start`, `end`
    /// (rad per unit of s; zero when `None`). Slopes with another condition are refused.
    pub fn named(name: &str, start: Option<Vec<f64>>, end: Option<Vec<f64>>, dof: usize) -> Result<Self, UnknownName> {
        let unknown = UnknownName { what: "spline boundary", expected: Self::NAMES };
        match name {
            "clamped" => Ok(Boundary::Clamped {
                start: start.unwrap_or_else(|| vec![0.0; dof]),
                end: end.unwrap_or_else(|| vec![0.0; dof]),
            }),
            _ if start.is_some() || end.is_some() => {
                Err(UnknownName { what: "spline boundary with slopes", expected: &["clamped"] })
            }
            "not_a_knot" => Ok(Boundary::NotAKnot),
            "natural" => Ok(Boundary::Natural),
            _ => Err(unknown),
        }
    }
}

impl RefinementOutcome {
    /// The name of the outcome (`target_met`, `max_rounds`, `max_intervals`,
    /// `no_dense_check`, `solve_failed`), as serde writes its tag.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::TargetMet => "target_met",
            Self::MaxRounds => "max_rounds",
            Self::MaxIntervals => "max_intervals",
            Self::NoDenseCheck => "no_dense_check",
            Self::SolveFailed { .. } => "solve_failed",
        }
    }
}

impl fmt::Display for RefinementOutcome {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn serde_name<T: serde::Serialize>(x: T) -> String {
        serde_json::to_value(x).unwrap().as_str().unwrap().to_string()
    }

    #[test]
    fn names_are_the_serde_names_and_parse_back() {
        for n in SolveStatus::NAMES {
            let s: SolveStatus = n.parse().unwrap();
            assert_eq!(serde_name(s), *n);
        }
        for n in RowKind::NAMES {
            assert_eq!(serde_name(n.parse::<RowKind>().unwrap()), *n);
        }
        for n in Backend::NAMES {
            assert_eq!(serde_name(n.parse::<Backend>().unwrap()), *n);
        }
        for n in BackendUsed::NAMES {
            assert_eq!(serde_name(n.parse::<BackendUsed>().unwrap()), *n);
        }
        assert_eq!(serde_name(RefinementOutcome::MaxRounds), RefinementOutcome::MaxRounds.as_str());
    }

    #[test]
    fn rows_on_no_joint_are_named_without_one() {
        use crate::rows::RowLabel;
        let name = |kind, joint| RowLabel { kind, joint }.to_string();
        assert_eq!(name(RowKind::Input, 1), "q2 input");
        assert_eq!(name(RowKind::ToolSpeed, 0), "tool speed");
        assert_eq!(name(RowKind::ToolAcceleration, 1), "tool acceleration 2");
        assert_eq!(name(RowKind::User, 0), "user row 1");
        let joints: Vec<bool> = RowKind::NAMES.iter().map(|n| n.parse::<RowKind>().unwrap().has_joint()).collect();
        assert_eq!(joints, [true, true, true, true, true, false, false, false]);
        assert_eq!(RowLabel { kind: RowKind::ToolSpeed, joint: 0 }.joint(), None);
    }
}
