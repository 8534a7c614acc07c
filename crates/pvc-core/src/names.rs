//! The names users type for the core's enums (problem files, Python keywords, logs), each
//! once: `as_str` / [`Display`](core::fmt::Display) and [`FromStr`](core::str::FromStr), and
//! `NAMES` listing every name in declaration order. [`Reason::as_str`] lives with `Reason`.
//!
//! [`Reason::as_str`]: crate::pvc::Reason::as_str

use core::fmt;

use crate::closed_loop::Outcome;
use crate::integrator::Integrator;
use crate::pvc::{BoundsPolicy, Interpolation};

/// A name that is none of an enum's names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UnknownName {
    /// What was being named (`bounds_policy`, `integrator`, …).
    pub what: &'static str,
    /// The names it can be.
    pub expected: &'static [&'static str],
}

impl fmt::Display for UnknownName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "not a known {}; expected one of ", self.what)?;
        for (i, n) in self.expected.iter().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            f.write_str(n)?;
        }
        Ok(())
    }
}

/// Implements `NAMES`, `as_str`, `Display` and `FromStr` for a field-less enum from
/// `Variant => "name"` pairs (used for pvc-opt's enums too, so the pattern exists once).
#[macro_export]
macro_rules! enum_names {
    ($ty:ty, $what:literal, $($variant:ident => $name:literal),+ $(,)?) => {
        impl $ty {
            /// Every name, in declaration order.
            pub const NAMES: &'static [&'static str] = &[$($name),+];

            /// The name as users type it (snake_case).
            pub fn as_str(self) -> &'static str {
                match self {
                    $(Self::$variant => $name),+
                }
            }
        }

        impl ::core::fmt::Display for $ty {
            fn fmt(&self, f: &mut ::core::fmt::Formatter<'_>) -> ::core::fmt::Result {
                f.write_str(self.as_str())
            }
        }

        impl ::core::str::FromStr for $ty {
            type Err = $crate::names::UnknownName;

            fn from_str(s: &str) -> Result<Self, $crate::names::UnknownName> {
                match s {
                    $($name => Ok(Self::$variant),)+
                    _ => Err($crate::names::UnknownName { what: $what, expected: Self::NAMES }),
                }
            }
        }
    };
}

crate::enum_names!(BoundsPolicy, "bounds_policy", PassThrough => "pass_through", Decelerate => "decelerate", HardestJoint => "hardest_joint");
crate::enum_names!(Integrator, "integrator", ForwardEuler => "forward_euler", ExactConstantAcceleration => "exact");
crate::enum_names!(Interpolation, "interpolation", Linear => "linear", SquaredSpeed => "squared_speed");
crate::enum_names!(Outcome, "outcome", ReachedEnd => "reached_end", TimeLimit => "time_limit", Stalled => "stalled");

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_parses_back_to_its_variant() {
        for n in BoundsPolicy::NAMES {
            assert_eq!(n.parse::<BoundsPolicy>().unwrap().as_str(), *n);
        }
        for n in Integrator::NAMES {
            assert_eq!(n.parse::<Integrator>().unwrap().as_str(), *n);
        }
        for n in Interpolation::NAMES {
            assert_eq!(n.parse::<Interpolation>().unwrap().as_str(), *n);
        }
        for n in Outcome::NAMES {
            assert_eq!(n.parse::<Outcome>().unwrap().as_str(), *n);
        }
        assert_eq!("exact".parse::<Integrator>(), Ok(Integrator::ExactConstantAcceleration));
        assert!("Exact".parse::<Integrator>().is_err());
    }
}
