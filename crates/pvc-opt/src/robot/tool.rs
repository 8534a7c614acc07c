//! Limits on the tool point (the tool frame's origin), from the forward kinematics: with
//! `q̇ = f' √b`, `q̈ = f' a + f'' b`, the tool's velocity is `J_v f' √b` and its acceleration
//! `J_v f' a + (J_v f'' + J̇_v(q, f') f') b` (`J̇_v q̇` is quadratic in `q̇`).
//!
//! - Speed `|J_v f'| ṡ ≤ v_max`: the `b`-only row `|J_v f'|² b ≤ v_max²` (exact).
//! - Acceleration per axis `|p̈_x|, |p̈_y|, |p̈_z| ≤ a_max` (root axes): three linear rows (exact).
//! - Acceleration norm `|p̈| ≤ a_max`: rows carry no cone, so the ball is replaced by the
//!   polytope `|n·p̈| ≤ κ a_max` over the 13 directions `n` of the cube's faces, edges and
//!   corners, with `κ` = [`NORM_POLYTOPE_SCALE`] = cos 27.6°, the largest angle between any
//!   direction and its nearest `n`. The polytope lies **inside** the ball (conservative):
//!   every admissible acceleration has norm ≤ `a_max`, and at worst 11.4 % of the bound is
//!   given away. Both backends take these rows as they take any other.

use std::sync::Arc;

use nalgebra::Vector3;

use super::error::RobotError;
use super::model::RobotModel;
use super::shared::SharedModel;
use crate::rows::{Constraint, PathPoint, Row, RowKind, RowLabel};

/// `κ = 1/√(9 − 2√2 − 2√6)`: the cosine of the covering angle of the 26 unit vectors
/// `(±1|0, ±1|0, ±1|0)/|·|` (the circumcentre of the spherical triangle between a face, an
/// edge and a corner direction is `(1, √2 − 1, √3 − √2)/|·|`).
pub const NORM_POLYTOPE_SCALE: f64 = 0.886_451_886_282_891_3;

/// `|tool velocity| ≤ v_max` (m/s): one `b`-only row, kind `ToolSpeed`.
#[derive(Clone, Debug)]
pub struct ToolSpeedLimit {
    shared: SharedModel,
    v_max: f64,
}

impl ToolSpeedLimit {
    /// The tool point's speed at most `v_max` (m/s, finite and positive).
    pub fn new(model: Arc<RobotModel>, v_max: f64) -> Result<Self, RobotError> {
        positive("tool speed limit", v_max, "m/s")?;
        Ok(Self { shared: SharedModel::new(model), v_max })
    }

    /// The limit (m/s).
    pub fn v_max(&self) -> f64 {
        self.v_max
    }
}

fn positive(what: &'static str, v: f64, unit: &str) -> Result<(), RobotError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(RobotError::BadLimit { what, reason: format!("{v} {unit} must be finite and positive") })
    }
}

fn path_ok(model: &RobotModel, p: &PathPoint<'_>) -> bool {
    let n = model.dof();
    p.q.len() >= n && p.dq.len() >= n && p.ddq.len() >= n
}

impl Constraint for ToolSpeedLimit {
    fn num_rows(&self) -> usize {
        1
    }

    fn rows(&self, p: &PathPoint<'_>, out: &mut Vec<Row>) {
        let c = self.shared.with(|model, ws| {
            if !path_ok(model, p) {
                return f64::NAN;
            }
            model.set_configuration(ws, p.q);
            model.tool_velocity(ws, p.dq).norm_squared()
        });
        out.push(Row {
            m: 0.0,
            c,
            d: 0.0,
            g: 0.0,
            lo: f64::NEG_INFINITY,
            hi: self.v_max * self.v_max,
            label: RowLabel { kind: RowKind::ToolSpeed, joint: 0 },
        });
    }

    fn dof(&self) -> Option<usize> {
        Some(self.shared.model.dof())
    }

    fn name(&self) -> &str {
        "tool speed limit"
    }
}

/// A bound on the tool point's linear acceleration (m/s²), per axis or on its norm (see the
/// module docs). Rows of kind `ToolAcceleration`, numbered by direction.
#[derive(Clone, Debug)]
pub struct ToolAccelerationLimit {
    shared: SharedModel,
    a_max: f64,
    directions: Vec<Vector3<f64>>,
    bound: f64,
}

impl ToolAccelerationLimit {
    /// `|p̈_x|, |p̈_y|, |p̈_z| ≤ a_max` (m/s², root axes): three rows.
    pub fn per_axis(model: Arc<RobotModel>, a_max: f64) -> Result<Self, RobotError> {
        positive("tool acceleration limit", a_max, "m/s²")?;
        let directions = vec![Vector3::x(), Vector3::y(), Vector3::z()];
        Ok(Self { shared: SharedModel::new(model), a_max, directions, bound: a_max })
    }

    /// `|p̈| ≤ a_max` (m/s²), conservatively by 13 two-sided rows (see the module docs).
    pub fn norm(model: Arc<RobotModel>, a_max: f64) -> Result<Self, RobotError> {
        positive("tool acceleration limit", a_max, "m/s²")?;
        Ok(Self {
            shared: SharedModel::new(model),
            a_max,
            directions: cube_directions(),
            bound: NORM_POLYTOPE_SCALE * a_max,
        })
    }

    /// The limit (m/s²).
    pub fn a_max(&self) -> f64 {
        self.a_max
    }

    /// The unit directions `n` of the rows `|n·p̈| ≤ bound`.
    pub fn directions(&self) -> &[Vector3<f64>] {
        &self.directions
    }

    /// The bound of every row (m/s²): `a_max` per axis, `κ a_max` for the norm.
    pub fn row_bound(&self) -> f64 {
        self.bound
    }
}

/// One of each opposite pair of the 26 directions `(±1|0, ±1|0, ±1|0)`, normalised.
pub(crate) fn cube_directions() -> Vec<Vector3<f64>> {
    let mut out = Vec::with_capacity(13);
    for x in -1..=1 {
        for y in -1..=1 {
            for z in -1..=1 {
                let v = Vector3::new(x as f64, y as f64, z as f64);
                // keep the representative whose first nonzero entry is positive
                let first = [x, y, z].into_iter().find(|&c| c != 0);
                if first == Some(1) {
                    out.push(v.normalize());
                }
            }
        }
    }
    out
}

impl Constraint for ToolAccelerationLimit {
    /// Its rows involve `a` through `m = f'`-weighted terms: none limits `b` alone between
    /// the nodes (only where `f' = 0` exactly, which the nodes' own rows cover), so the
    /// chord sampling skips them.
    fn b_only_rows(&self, _: &PathPoint<'_>, _: &mut Vec<Row>) {}

    fn num_rows(&self) -> usize {
        self.directions.len()
    }

    fn rows(&self, p: &PathPoint<'_>, out: &mut Vec<Row>) {
        let (ma, cb) = self.shared.with(|model, ws| {
            if !path_ok(model, p) {
                let nan = Vector3::repeat(f64::NAN);
                return (nan, nan);
            }
            model.set_configuration(ws, p.q);
            let ma = model.tool_velocity(ws, p.dq);
            let (bias, _) = model.tool_bias_acceleration(ws, p.dq);
            (ma, model.tool_velocity(ws, p.ddq) + bias)
        });
        for (k, n) in self.directions.iter().enumerate() {
            out.push(Row {
                m: n.dot(&ma),
                c: n.dot(&cb),
                d: 0.0,
                g: 0.0,
                lo: -self.bound,
                hi: self.bound,
                label: RowLabel { kind: RowKind::ToolAcceleration, joint: k },
            });
        }
    }

    fn dof(&self) -> Option<usize> {
        Some(self.shared.model.dof())
    }

    fn name(&self) -> &str {
        "tool acceleration limit"
    }
}
