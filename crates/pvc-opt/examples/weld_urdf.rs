//! A welding-like task on the bundled IRB140 URDF: the tool point runs along a 0.4 m straight
//! seam at a fixed orientation (torch pointing down), rest to rest, with the torques by
//! inverse dynamics (`<limit effort>`), the joint speeds (`<limit velocity>`) and a prescribed
//! maximum tool speed. Prints the traversal time and where the tool-speed limit is active.
//!
//! Run: `cargo run --release -p pvc-opt --example weld_urdf [tool speed in m/s, default 0.1]`

use std::sync::Arc;

use pvc_opt::robot::{urdf_velocity_limits, RobotModel, ToolFrame, ToolSpeedLimit, TorqueLimits};
use pvc_opt::rows::{Constraint, PathPoint};
use pvc_opt::{solve, Problem, SolveSettings};

const URDF: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/robots/irb140.urdf");

/// Start configuration (rad): torch pointing straight down (`q2 + q3 + q5 = π/2`).
const Q_START: [f64; 6] = [-0.4, 0.4, 0.3, 0.0, std::f64::consts::FRAC_PI_2 - 0.7, 0.0];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let v_max: f64 = std::env::args().nth(1).map(|a| a.parse()).transpose()?.unwrap_or(0.1);
    let model = Arc::new(RobotModel::from_urdf_file(URDF, &ToolFrame::link("tool0"))?);
    let mut ws = model.workspace();
    model.set_configuration(&mut ws, &Q_START);
    let p0 = model.tool_position(&ws);
    let end = [p0.x, p0.y + 0.4, p0.z];
    let path = model.tool_line_path(&Q_START, end, 41)?;
    let speed = ToolSpeedLimit::new(model.clone(), v_max)?;
    let problem = Problem::new(Arc::new(path.clone()))
        .with(TorqueLimits::from_urdf(model.clone())?)
        .with(urdf_velocity_limits(&model)?)
        .with(speed.clone());
    let sol = solve(&problem, &SolveSettings::default())?;
    // where |J_v f'| ṡ is within 0.1 % of v_max at the nodes (b is capped over each interval, so a
    // node sits a little below the limit where the path speed varies between nodes)
    let (mut q, mut dq, mut ddq) = (vec![0.0; 6], vec![0.0; 6], vec![0.0; 6]);
    let mut active = 0;
    let mut fastest: f64 = 0.0;
    for (k, &s) in sol.s.iter().enumerate() {
        pvc_core::path::PathEval::eval(&path, s, &mut q, &mut dq, &mut ddq);
        let mut rows = Vec::new();
        speed.rows(&PathPoint { s, q: &q, dq: &dq, ddq: &ddq }, &mut rows);
        let tcp = (rows[0].c * sol.b[k]).sqrt();
        fastest = fastest.max(tcp);
        active += usize::from(tcp >= v_max * (1.0 - 1e-3));
    }
    println!(
        "IRB140 URDF, 0.4 m seam from ({:.3}, {:.3}, {:.3}) m, tool speed <= {v_max} m/s: T = {:.4} s ({:?}, N = {})",
        p0.x,
        p0.y,
        p0.z,
        sol.traversal_time,
        sol.backend,
        sol.intervals()
    );
    println!(
        "tool-speed limit active (within 0.1 %) at {active} of {} nodes ({:.1} %); fastest tool speed {fastest:.6} m/s; dense check {:.1e}",
        sol.s.len(),
        100.0 * active as f64 / sol.s.len() as f64,
        sol.check.dense_max
    );
    Ok(())
}
