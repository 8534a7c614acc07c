//! The robot's link frames at a configuration, as a 3D viewer wants them (pvc-log's `/tf`):
//! one transform per moving joint of the chain, URDF parent link → child link, so that a
//! viewer that loads the same URDF (Foxglove's URDF layer) places every link, and the tool
//! frame relative to the tool link.

use nalgebra::{Rotation3, UnitQuaternion};

use super::model::{RobotModel, Workspace};
use super::spatial::Placement;

/// Name of the tool frame in [`RobotModel::link_frames`] (child of the tool link).
pub const TOOL_FRAME: &str = "pvc_tool";

/// A frame relative to its parent: `x_parent = R x_child + translation`.
#[derive(Clone, Debug, PartialEq)]
pub struct LinkFrame {
    /// Parent frame (a URDF link).
    pub parent: String,
    /// Child frame (a URDF link, or [`TOOL_FRAME`]).
    pub child: String,
    /// Child origin in the parent frame (m).
    pub translation: [f64; 3],
    /// Rotation child → parent, unit quaternion `(x, y, z, w)`.
    pub rotation: [f64; 4],
}

fn frame(parent: &str, child: &str, x: &Placement) -> LinkFrame {
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(x.r));
    LinkFrame {
        parent: parent.to_string(),
        child: child.to_string(),
        translation: [x.p.x, x.p.y, x.p.z],
        rotation: [q.i, q.j, q.k, q.w],
    }
}

impl RobotModel {
    /// The moving joints' frames at the configuration `q` (rad or m, length n) and the tool
    /// frame ([`TOOL_FRAME`], child of the tool link). `ws` is only used as scratch.
    pub fn link_frames(&self, ws: &mut Workspace, q: &[f64]) -> Vec<LinkFrame> {
        self.set_configuration(ws, q);
        let mut out: Vec<LinkFrame> = self
            .joints
            .iter()
            .enumerate()
            .map(|(i, j)| {
                let x = j.urdf_origin.compose(&j.motion.placement(q.get(i).copied().unwrap_or(0.0)));
                frame(&j.parent_link, &j.link, &x)
            })
            .collect();
        out.push(frame(&self.tool_link, TOOL_FRAME, &self.tool_offset));
        out
    }
}
