//! Loading a [`RobotModel`] from URDF text (parsed by `urdf-rs`): the chain from the root link
//! to the chosen tool link, fixed joints merged into the body before them, and every joint off
//! that chain **held at 0** and merged likewise (its subtree's mass still loads the chain, as
//! a gripper's fingers load the flange). Every rule that the URDF must satisfy is checked
//! here, with the link or joint it concerns.

use std::collections::HashMap;

use nalgebra::{Matrix3, SymmetricEigen, Unit, Vector3};

use super::error::RobotError;
use super::model::{ChainJoint, JointLimits, JointMotion, RobotModel, STANDARD_GRAVITY};
use super::spatial::{Inertia, Placement};

/// Largest URDF file read (bytes), checked before reading: 16 MiB (a Panda's URDF is ~30 kB).
pub const MAX_URDF_BYTES: u64 = 16 << 20;

/// Most moving joints on the chain to the tool.
pub const MAX_CHAIN_JOINTS: usize = 64;

/// The tool frame: a URDF link and a fixed offset in that link's frame.
#[derive(Clone, Debug, PartialEq)]
pub struct ToolFrame {
    /// Name of the tool link.
    pub link: String,
    /// Tool frame in the link's frame (identity by default).
    pub offset: Placement,
}

impl ToolFrame {
    /// The frame of link `name`.
    pub fn link(name: &str) -> Self {
        Self { link: name.to_string(), offset: Placement::identity() }
    }

    /// With a fixed offset `xyz` (m) and URDF-style `rpy` (rad) in the link's frame.
    pub fn with_offset(mut self, xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        self.offset = Placement::from_xyz_rpy(xyz, rpy);
        self
    }
}

impl RobotModel {
    /// Reads the URDF file at `path` (at most [`MAX_URDF_BYTES`]); see [`from_urdf_str`](Self::from_urdf_str).
    pub fn from_urdf_file(path: impl AsRef<std::path::Path>, tool: &ToolFrame) -> Result<Self, RobotError> {
        let path = path.as_ref();
        let io = |e: std::io::Error| RobotError::Io { path: path.display().to_string(), message: e.to_string() };
        let len = std::fs::metadata(path).map_err(io)?.len();
        if len > MAX_URDF_BYTES {
            return Err(RobotError::Io {
                path: path.display().to_string(),
                message: format!("{len} bytes is above the limit of {MAX_URDF_BYTES}"),
            });
        }
        Self::from_urdf_str(&std::fs::read_to_string(path).map_err(io)?, tool)
    }

    /// Builds the chain from the URDF's root link to `tool`. Gravity is `(0, 0, −9.81)` m/s²
    /// in the root frame.
    pub fn from_urdf_str(text: &str, tool: &ToolFrame) -> Result<Self, RobotError> {
        let robot = urdf_rs::read_from_string(text).map_err(|e| malformed(text, &e.to_string()))?;
        for link in &robot.links {
            check_link(link)?;
        }
        let tree = Tree::new(&robot)?;
        let chain = tree.chain_to(&tool.link)?;
        if chain.len() > MAX_CHAIN_JOINTS {
            return Err(RobotError::NotATree(format!(
                "{} joints between the root and \"{}\", more than {MAX_CHAIN_JOINTS}",
                chain.len(),
                tool.link
            )));
        }
        for &j in &chain {
            check_chain_joint(&robot.joints[j])?;
        }
        check_finite_pose(&tool.offset, "tool offset")?;
        let model = Builder::new(&robot, &tree, &chain).build(tool)?;
        if model.joints.is_empty() {
            return Err(RobotError::NoJoints { root: model.root, tool: tool.link.clone() });
        }
        if model.moving_mass() <= 0.0 {
            return Err(RobotError::ZeroMassChain { root: model.root, tool: tool.link.clone() });
        }
        Ok(model)
    }
}

/// Parent joint of every link, children of every link, and the root.
struct Tree<'a> {
    robot: &'a urdf_rs::Robot,
    link_index: HashMap<&'a str, usize>,
    parent_joint: Vec<Option<usize>>,
    child_joints: Vec<Vec<usize>>,
    root: usize,
}

impl<'a> Tree<'a> {
    fn new(robot: &'a urdf_rs::Robot) -> Result<Self, RobotError> {
        let link_index: HashMap<&str, usize> =
            robot.links.iter().enumerate().map(|(i, l)| (l.name.as_str(), i)).collect();
        let mut parent_joint = vec![None; robot.links.len()];
        let mut child_joints = vec![Vec::new(); robot.links.len()];
        for (j, joint) in robot.joints.iter().enumerate() {
            let find = |name: &str| {
                link_index
                    .get(name)
                    .copied()
                    .ok_or_else(|| RobotError::DanglingJoint { joint: joint.name.clone(), link: name.to_string() })
            };
            let (parent, child) = (find(&joint.parent.link)?, find(&joint.child.link)?);
            if let Some(other) = parent_joint[child] {
                let other: &urdf_rs::Joint = &robot.joints[other];
                return Err(RobotError::NotATree(format!(
                    "link \"{}\" is the child of both joint \"{}\" and joint \"{}\"",
                    joint.child.link, other.name, joint.name
                )));
            }
            parent_joint[child] = Some(j);
            child_joints[parent].push(j);
        }
        let roots: Vec<usize> = (0..robot.links.len()).filter(|&l| parent_joint[l].is_none()).collect();
        let root = match roots.as_slice() {
            [r] => *r,
            [] => return Err(RobotError::NotATree("no root link (every link has a parent: a cycle)".into())),
            many => {
                let names: Vec<&str> = many.iter().map(|&l| robot.links[l].name.as_str()).collect();
                return Err(RobotError::NotATree(format!("several root links: {}", names.join(", "))));
            }
        };
        Ok(Self { robot, link_index, parent_joint, child_joints, root })
    }

    /// Joint indices from the root to `tool`, in order.
    fn chain_to(&self, tool: &str) -> Result<Vec<usize>, RobotError> {
        let Some(&tool_index) = self.link_index.get(tool) else {
            let mut known: Vec<&str> = self.robot.links.iter().map(|l| l.name.as_str()).collect();
            known.truncate(40);
            return Err(RobotError::UnknownLink { link: tool.to_string(), known: known.join(", ") });
        };
        let mut chain = Vec::new();
        let mut link = tool_index;
        while let Some(j) = self.parent_joint[link] {
            if chain.len() > self.robot.joints.len() {
                return Err(RobotError::NotATree(format!("a cycle through link \"{tool}\"")));
            }
            chain.push(j);
            link = self.link_index[self.robot.joints[j].parent.link.as_str()];
        }
        if link != self.root {
            return Err(RobotError::NotATree(format!("link \"{tool}\" is not connected to the root")));
        }
        chain.reverse();
        Ok(chain)
    }
}

/// Walks the tree from the root, assigning every link to a body (the last moving chain joint
/// above it) with its placement in that body's frame.
struct Builder<'a> {
    robot: &'a urdf_rs::Robot,
    tree: &'a Tree<'a>,
    on_chain: Vec<bool>,
    joints: Vec<ChainJoint>,
    /// Body of each link (`None`: the fixed base) and the link's frame in the body's frame.
    link_body: Vec<Option<(Option<usize>, Placement)>>,
    locked: Vec<String>,
}

impl<'a> Builder<'a> {
    fn new(robot: &'a urdf_rs::Robot, tree: &'a Tree<'a>, chain: &[usize]) -> Self {
        let mut on_chain = vec![false; robot.joints.len()];
        chain.iter().for_each(|&j| on_chain[j] = true);
        Self { robot, tree, on_chain, joints: Vec::new(), link_body: vec![None; robot.links.len()], locked: Vec::new() }
    }

    fn build(mut self, tool: &ToolFrame) -> Result<RobotModel, RobotError> {
        let mut stack = vec![self.tree.root];
        self.link_body[self.tree.root] = Some((None, Placement::identity()));
        while let Some(link) = stack.pop() {
            let (body, at) = self.link_body[link].expect("visited links have a body");
            self.add_inertia(link, body, &at);
            for &j in &self.tree.child_joints[link] {
                let joint = &self.robot.joints[j];
                let child = self.tree.link_index[joint.child.link.as_str()];
                let origin = pose(&joint.origin);
                let moving = self.on_chain[j] && joint.joint_type != urdf_rs::JointType::Fixed;
                if moving {
                    self.joints.push(chain_joint(joint, at.compose(&origin))?);
                    self.link_body[child] = Some((Some(self.joints.len() - 1), Placement::identity()));
                } else {
                    if joint.joint_type != urdf_rs::JointType::Fixed {
                        self.locked.push(joint.name.clone());
                    }
                    self.link_body[child] = Some((body, at.compose(&origin)));
                }
                stack.push(child);
            }
        }
        let tool_index = self.tree.link_index[tool.link.as_str()];
        let (_, at) = self.link_body[tool_index].expect("the tool is on the tree");
        Ok(RobotModel {
            name: self.robot.name.clone(),
            root: self.robot.links[self.tree.root].name.clone(),
            tool_link: tool.link.clone(),
            tool: at.compose(&tool.offset),
            tool_offset: tool.offset,
            joints: self.joints,
            gravity: Vector3::new(0.0, 0.0, -STANDARD_GRAVITY),
            locked_joints: self.locked,
        })
    }

    fn add_inertia(&mut self, link: usize, body: Option<usize>, at: &Placement) {
        let Some(body) = body else { return };
        let inertial = &self.robot.links[link].inertial;
        let frame = at.compose(&pose(&inertial.origin));
        let i = &inertial.inertia;
        let i_com = Matrix3::new(i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz);
        let local = Inertia { mass: inertial.mass.value, com: Vector3::zeros(), i_com };
        let joint = &mut self.joints[body];
        joint.inertia = joint.inertia.merged(&local.transformed(&frame));
    }
}

fn pose(p: &urdf_rs::Pose) -> Placement {
    Placement::from_xyz_rpy(p.xyz.0, p.rpy.0)
}

fn chain_joint(joint: &urdf_rs::Joint, origin: Placement) -> Result<ChainJoint, RobotError> {
    let axis = Unit::new_normalize(Vector3::from(joint.axis.xyz.0));
    let (motion, continuous) = match joint.joint_type {
        urdf_rs::JointType::Revolute => (JointMotion::Revolute(axis), false),
        urdf_rs::JointType::Continuous => (JointMotion::Revolute(axis), true),
        urdf_rs::JointType::Prismatic => (JointMotion::Prismatic(axis), false),
        _ => unreachable!("checked by check_chain_joint"),
    };
    let l = &joint.limit;
    let dynamics = joint.dynamics.clone().unwrap_or_default();
    let (lower, upper) = if continuous { (f64::NEG_INFINITY, f64::INFINITY) } else { (l.lower, l.upper) };
    Ok(ChainJoint {
        name: joint.name.clone(),
        link: joint.child.link.clone(),
        parent_link: joint.parent.link.clone(),
        urdf_origin: pose(&joint.origin),
        origin,
        motion,
        inertia: Inertia::zero(),
        limits: JointLimits {
            lower,
            upper,
            effort: l.effort,
            velocity: l.velocity,
            damping: dynamics.damping,
            friction: dynamics.friction,
        },
    })
}

fn check_chain_joint(joint: &urdf_rs::Joint) -> Result<(), RobotError> {
    use urdf_rs::JointType as T;
    let kind = match joint.joint_type {
        T::Revolute | T::Continuous | T::Prismatic | T::Fixed => None,
        T::Floating => Some("floating"),
        T::Planar => Some("planar"),
        T::Spherical => Some("spherical"),
    };
    if let Some(kind) = kind {
        return Err(RobotError::UnsupportedJoint { joint: joint.name.clone(), kind: kind.into() });
    }
    if let Some(m) = &joint.mimic {
        return Err(RobotError::Mimic { joint: joint.name.clone(), mimics: m.joint.clone() });
    }
    let element = || format!("joint \"{}\"", joint.name);
    check_finite_pose(&pose(&joint.origin), &element())?;
    let axis = joint.axis.xyz.0;
    if joint.joint_type != T::Fixed && !(axis.iter().all(|x| x.is_finite()) && axis.iter().any(|&x| x != 0.0)) {
        return Err(RobotError::BadAxis { joint: joint.name.clone(), axis });
    }
    let d = joint.dynamics.clone().unwrap_or_default();
    for (what, v) in [("<dynamics damping>", d.damping), ("<dynamics friction>", d.friction)] {
        if !v.is_finite() || v < 0.0 {
            return Err(RobotError::NonFinite { element: element(), what });
        }
    }
    Ok(())
}

fn check_finite_pose(p: &Placement, element: &str) -> Result<(), RobotError> {
    if p.r.iter().chain(p.p.iter()).all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(RobotError::NonFinite { element: element.to_string(), what: "<origin xyz rpy>" })
    }
}

/// Mass ≥ 0; rotational inertia symmetric positive semi-definite with principal moments that
/// satisfy the triangle inequality (tolerance 1e-9 of the largest moment).
fn check_link(link: &urdf_rs::Link) -> Result<(), RobotError> {
    let inertial = &link.inertial;
    let mass = inertial.mass.value;
    if !mass.is_finite() || mass < 0.0 {
        return Err(RobotError::Mass { link: link.name.clone(), mass });
    }
    check_finite_pose(&pose(&inertial.origin), &format!("link \"{}\" <inertial>", link.name))?;
    let i = &inertial.inertia;
    let m = Matrix3::new(i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz);
    if !m.iter().all(|x| x.is_finite()) {
        return Err(RobotError::NonFinite { element: format!("link \"{}\"", link.name), what: "<inertia>" });
    }
    let mut e = SymmetricEigen::new(m).eigenvalues;
    e.as_mut_slice().sort_by(f64::total_cmp);
    let tol = 1e-9 * e[2].abs().max(f64::MIN_POSITIVE);
    let reason = if e[0] < -tol {
        Some(format!("principal moment {:e} kg·m² is negative: not positive semi-definite", e[0]))
    } else if e[0] + e[1] < e[2] - tol {
        Some(format!("principal moments {:e} + {:e} < {:e} kg·m² break the triangle inequality", e[0], e[1], e[2]))
    } else {
        None
    };
    match reason {
        Some(reason) => Err(RobotError::Inertia { link: link.name.clone(), reason }),
        None => Ok(()),
    }
}

/// Attributes whose values are numbers (or lists of numbers).
const NUMERIC_ATTRIBUTES: [&str; 17] = [
    "xyz",
    "rpy",
    "value",
    "ixx",
    "ixy",
    "ixz",
    "iyy",
    "iyz",
    "izz",
    "lower",
    "upper",
    "effort",
    "velocity",
    "damping",
    "friction",
    "multiplier",
    "offset",
];

/// The parse error of `urdf-rs`, with the link or joint and attribute it concerns where a
/// scan of the text finds a value that is not a number (urdf-rs's messages carry no location).
fn malformed(text: &str, message: &str) -> RobotError {
    let message = message.trim_start_matches("custom: ");
    match locate_bad_number(text) {
        Some(place) => RobotError::Malformed(format!("{place} ({message})")),
        None => RobotError::Malformed(message.to_string()),
    }
}

fn locate_bad_number(text: &str) -> Option<String> {
    let mut from = 0;
    while let Some(eq) = text[from..].find("=\"").map(|i| from + i) {
        let value_start = eq + 2;
        let value_end = value_start + text[value_start..].find('"')?;
        from = value_end + 1;
        let name_start = text[..eq].rfind(|c: char| !(c.is_ascii_alphanumeric() || c == '_')).map_or(0, |i| i + 1);
        let (attr, value) = (&text[name_start..eq], &text[value_start..value_end]);
        if !NUMERIC_ATTRIBUTES.contains(&attr) || value.split_whitespace().all(|t| t.parse::<f64>().is_ok()) {
            continue;
        }
        let tag_start = text[..eq].rfind('<')? + 1;
        let tag = text[tag_start..].split(|c: char| c.is_whitespace() || c == '/' || c == '>').next()?;
        let owner = ["link", "joint"]
            .iter()
            .filter_map(|kind| text[..eq].rfind(&format!("<{kind} ")).map(|i| (i, *kind)))
            .max()
            .and_then(|(i, kind)| {
                let name = text[i..].split("name=\"").nth(1)?.split('"').next()?;
                Some(format!("{kind} \"{name}\""))
            })
            .unwrap_or_else(|| "the URDF".to_string());
        return Some(format!("{owner}: <{tag} {attr}=\"{value}\"> is not a number"));
    }
    None
}
