//! The 3D topics of a URDF robot's run (pvc-log's `scene`), once for both faces: the robot's
//! link frames on `/tf` every [`SCENE_PERIOD`] of simulated time (Foxglove's URDF layer, loaded
//! with the same URDF, animates the robot from them), and on `/scene/tool_path` the planned
//! tool path (the tool at `f(s_k)` on the profile's grid) and the followed one (the true tool
//! positions of the frames logged). Positions in m in the robot's root link frame, rotations
//! as unit quaternions `(x, y, z, w)`.
//!
//! A [`Scene`] is a sink: it keeps the true joint angles of every `SCENE_PERIOD`; [`Scene::write`]
//! adds the two channels to a run log after the run.

use std::io::{Seek, Write};
use std::sync::Arc;

use pvc_core::closed_loop::{Sink, StepRecord};
use pvc_core::path::PathEval;
use pvc_log::scene::{FrameTransform, SceneChannels, ToolPath, FOLLOWED_PATH, PLANNED_PATH};
use pvc_log::{LogError, RunLog};
use pvc_opt::robot::RobotModel;

use crate::path::JointPath;
use crate::simulate::{Nominal, SimSetup};
use crate::simulate_plants::PlantSetup;

/// Simulated time between two logged robot poses (s): 25 frames per second.
pub const SCENE_PERIOD: f64 = 0.04;

/// Colour (RGBA) and width (m) of the planned and the followed tool path.
const PLANNED_STYLE: ([f64; 4], f64) = ([0.6, 0.6, 0.6, 1.0], 0.002);
const FOLLOWED_STYLE: ([f64; 4], f64) = ([0.1, 0.5, 1.0, 1.0], 0.003);

/// The sampled poses of a URDF robot's run.
#[derive(Clone, Debug)]
pub struct Scene {
    model: Arc<RobotModel>,
    every: u64,
    samples: Vec<(f64, Vec<f64>)>,
}

impl Scene {
    /// The scene of a run of `setup`, if its plant is a URDF robot.
    pub fn of(setup: &SimSetup) -> Option<Self> {
        let PlantSetup::Robot { model, .. } = &setup.plant else {
            return None;
        };
        let every = ((SCENE_PERIOD / setup.pvc.h).round() as u64).max(1);
        Some(Self { model: model.clone(), every, samples: Vec::new() })
    }

    /// Writes `/tf` (one message per sampled period) and `/scene/tool_path` (the planned path
    /// at time 0, the followed one at the last sample) into `log`.
    pub fn write<W: Write + Seek>(
        &self,
        log: &mut RunLog<W>,
        path: &JointPath,
        nominal: &Nominal<'_>,
    ) -> Result<(), LogError> {
        let mcap = log.mcap();
        let channels = SceneChannels::add(mcap)?;
        let (model, mut ws) = (&self.model, self.model.workspace());
        let mut tool = |q: &[f64]| {
            model.set_configuration(&mut ws, q);
            let p = model.tool_position(&ws);
            [p.x, p.y, p.z]
        };
        let n = path.dof();
        let (mut q, mut dq, mut ddq) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let planned: Vec<[f64; 3]> = nominal
            .s
            .iter()
            .map(|&s| {
                path.eval(s, &mut q, &mut dq, &mut ddq);
                tool(&q)
            })
            .collect();
        let followed: Vec<[f64; 3]> = self.samples.iter().map(|(_, q)| tool(q)).collect();
        let strip = |id, points, (color, thickness)| ToolPath { id, frame: &model.root, points, color, thickness };
        channels.tool_path(mcap, 0.0, &strip(PLANNED_PATH, &planned, PLANNED_STYLE))?;
        let mut ws = model.workspace();
        for (t, q) in &self.samples {
            let frames: Vec<FrameTransform> = model
                .link_frames(&mut ws, q)
                .into_iter()
                .map(|f| FrameTransform {
                    parent: f.parent,
                    child: f.child,
                    translation: f.translation,
                    rotation: f.rotation,
                })
                .collect();
            channels.transforms(mcap, *t, &frames)?;
        }
        let t_end = self.samples.last().map_or(0.0, |s| s.0);
        channels.tool_path(mcap, t_end, &strip(FOLLOWED_PATH, &followed, FOLLOWED_STYLE))
    }
}

impl Sink for Scene {
    fn record(&mut self, r: &StepRecord) {
        if r.k.is_multiple_of(self.every) {
            self.samples.push((r.t, r.q[..r.dof].to_vec()));
        }
    }
}
