//! Errors of the URDF robot model: what is wrong and which URDF element (link or joint name)
//! it is in, in the user's terms.

/// A URDF that cannot be read, or describes a robot that cannot exist or cannot be planned for.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RobotError {
    /// The file could not be read.
    #[error("cannot read URDF file {path}: {message}")]
    Io { path: String, message: String },
    /// The text is not a URDF (malformed XML, a missing required attribute, a bad number).
    #[error("malformed URDF: {0}")]
    Malformed(String),
    /// The tool link (or another named link) is not in the URDF.
    #[error("link \"{link}\" is not in the URDF (links: {known})")]
    UnknownLink { link: String, known: String },
    /// A joint names a parent or child link the URDF does not define.
    #[error("joint \"{joint}\" refers to link \"{link}\", which is not in the URDF")]
    DanglingJoint { joint: String, link: String },
    /// Not a tree: no root, several roots, a link with two parents, or a cycle.
    #[error("the URDF is not a tree: {0}")]
    NotATree(String),
    /// A joint on the chain to the tool of a type pvc does not plan for.
    #[error("joint \"{joint}\" on the chain to the tool is {kind}; only revolute, continuous, prismatic and fixed joints are supported")]
    UnsupportedJoint { joint: String, kind: String },
    /// A mimic joint on the chain to the tool.
    #[error("joint \"{joint}\" on the chain to the tool mimics \"{mimics}\"; mimic joints are not supported")]
    Mimic { joint: String, mimics: String },
    /// A joint axis of zero length or not finite.
    #[error("joint \"{joint}\": axis {axis:?} is not a finite nonzero vector")]
    BadAxis { joint: String, axis: [f64; 3] },
    /// No moving joint between the root and the tool link.
    #[error(
        "no revolute, continuous or prismatic joint between the root link \"{root}\" and the tool link \"{tool}\""
    )]
    NoJoints { root: String, tool: String },
    /// A link with a negative or non-finite mass.
    #[error("link \"{link}\": mass {mass} kg must be finite and ≥ 0")]
    Mass { link: String, mass: f64 },
    /// A link whose rotational inertia is not positive semi-definite or breaks the triangle
    /// inequality `I_xx + I_yy ≥ I_zz` of its principal moments (no body has it).
    #[error("link \"{link}\": inertia is physically impossible ({reason})")]
    Inertia { link: String, reason: String },
    /// Every body moved by the chain's joints has zero mass: there are no dynamics to plan with.
    #[error("the chain from \"{root}\" to \"{tool}\" carries no mass (every moving link has mass 0)")]
    ZeroMassChain { root: String, tool: String },
    /// A `<limit>` value pvc needs is missing or not positive.
    #[error("joint \"{joint}\" (q{index}): <limit {attribute}> is missing or not positive ({value})")]
    MissingLimit { joint: String, index: usize, attribute: &'static str, value: f64 },
    /// A number in the URDF (origin, axis, inertia, dynamics, limit) or in the tool offset is
    /// not finite.
    #[error("{element}: {what} is not finite")]
    NonFinite { element: String, what: &'static str },
    /// A limit given separately (acceleration, tool speed) is not finite and positive, or has
    /// the wrong length.
    #[error("{what}: {reason}")]
    BadLimit { what: &'static str, reason: String },
}
