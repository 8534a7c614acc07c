//! The names users type and read for pvc-opt's enums (problem files, Python, JSON, MCAP),
//! each once and equal to their serde names: `as_str` / `Display`, `FromStr`, `NAMES`.

use std::fmt;
use std::str::FromStr;

pub use pvc_core::names::UnknownName;

use crate::rows::RowKind;
use crate::{Backend, BackendUsed, RefinementOutcome, SolveStatus};

macro_rules! names {
    ($ty:ty, $what:literal, $($variant:ident => $name:literal),+ $(,)?) => {
        impl $ty {
            /// Every name, in declaration order (the serde names).
            pub const NAMES: &'static [&'static str] = &[$($name),+];

            /// The name as users type and read it (snake_case, as serde writes it).
            pub fn as_str(self) -> &'static str {
                match self {
                    $(Self::$variant => $name),+
                }
            }
        }

        impl fmt::Display for $ty {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.as_str())
            }
        }

        impl FromStr for $ty {
            type Err = UnknownName;

            fn from_str(s: &str) -> Result<Self, UnknownName> {
                match s {
                    $($name => Ok(Self::$variant),)+
                    _ => Err(UnknownName { what: $what, expected: Self::NAMES }),
                }
            }
        }
    };
}

names!(Backend, "backend", Auto => "auto", Socp => "socp", Reachability => "reachability");
names!(BackendUsed, "backend", Socp => "socp", Scp => "scp", Reachability => "reachability");
names!(RowKind, "row kind", Input => "input", Velocity => "velocity", Acceleration => "acceleration", Other => "other");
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
);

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
}
