//! Evaluates a URDF model at given states, for comparisons with other implementations
//! (`tests/python/test_robot_pinocchio.py` compares it with Pinocchio).
//!
//! Reads one JSON object on stdin:
//! `{"urdf": "path", "tool": "link", "states": [{"q": [..], "qd": [..], "qdd": [..], "tau_in": [..]}, ..]}`
//! (`tau_in` optional)
//! and writes one JSON object on stdout: `{"joints": [names], "locked": [names], "states":
//! [{"tau", "gravity", "mass" (n×n row-major), "position" (m), "rotation" (3×3 row-major),
//! "jacobian" (6×n row-major, linear rows first), "bias_linear", "bias_angular", "forward"
//! (q̈ under `tau_in`, with the URDF's damping and Coulomb friction)}]}` — SI units, radians,
//! root frame, torques with gravity and without friction.
//!
//! With `"solve": {"waypoints": [[..], ..], "intervals": N, "backend": "socp" | "reachability",
//! "velocity_limits": true | false}` it also solves the time-optimal problem on the C2 spline
//! through the waypoints (uniform parametrisation on `s ∈ [0, 1]`, not-a-knot ends) with the
//! URDF's effort limits (and velocity limits unless `false`), rest to rest, on the uniform grid of N intervals (no refinement), and adds
//! `"solve": {"traversal_time" (s), "solve_seconds", "s", "b"}` (`benches/robot_vs_toppra.py`).
//!
//! Run: `echo '{...}' | cargo run -p pvc-opt --example robot_eval`

use std::io::Read;

use std::sync::Arc;

use pvc_opt::path::{CubicSpline, Parametrisation, SplineOptions};
use pvc_opt::robot::{urdf_velocity_limits, RobotModel, ToolFrame, TorqueLimits};
use pvc_opt::{solve, Backend, Problem, SolveSettings};
use serde_json::{json, Value};

fn numbers(v: &Value, key: &str, n: usize) -> Result<Vec<f64>, String> {
    let a = v.get(key).and_then(Value::as_array).ok_or(format!("state: \"{key}\" is not an array"))?;
    let x: Vec<f64> = a.iter().filter_map(Value::as_f64).collect();
    if x.len() != n || a.len() != n {
        return Err(format!("state: \"{key}\" needs {n} numbers, got {}", a.len()));
    }
    Ok(x)
}

fn evaluate(input: &Value) -> Result<Value, String> {
    let urdf = input.get("urdf").and_then(Value::as_str).ok_or("\"urdf\" (a path) is missing")?;
    let tool = input.get("tool").and_then(Value::as_str).ok_or("\"tool\" (a link name) is missing")?;
    let model = RobotModel::from_urdf_file(urdf, &ToolFrame::link(tool)).map_err(|e| e.to_string())?;
    let n = model.dof();
    let mut ws = model.workspace();
    let states = input.get("states").and_then(Value::as_array).ok_or("\"states\" is not an array")?;
    let mut out = Vec::with_capacity(states.len());
    for state in states {
        let (q, qd, qdd) = (numbers(state, "q", n)?, numbers(state, "qd", n)?, numbers(state, "qdd", n)?);
        model.set_configuration(&mut ws, &q);
        let (mut tau, mut gravity, mut mass, mut jac) =
            (vec![0.0; n], vec![0.0; n], vec![0.0; n * n], vec![0.0; 6 * n]);
        model.rnea(&mut ws, &qd, &qdd, true, &mut tau);
        model.rnea(&mut ws, &vec![0.0; n], &vec![0.0; n], true, &mut gravity);
        model.mass_matrix(&mut ws, &mut mass);
        model.tool_jacobian(&ws, &mut jac);
        let pose = model.tool_pose(&ws);
        let (bias_lin, bias_ang) = model.tool_bias_acceleration(&mut ws, &qd);
        let rotation: Vec<f64> = (0..9).map(|k| pose.r[(k / 3, k % 3)]).collect();
        // forward dynamics under the torques "tau_in" (default: the RNEA torques), friction included
        let tau_in = if state.get("tau_in").is_some() { numbers(state, "tau_in", n)? } else { tau.clone() };
        let mut forward = vec![0.0; n];
        model.forward_dynamics(&mut ws, &qd, &tau_in, &mut forward).map_err(|e| e.to_string())?;
        out.push(json!({
            "tau": tau,
            "gravity": gravity,
            "mass": mass,
            "position": pose.p.as_slice(),
            "rotation": rotation,
            "jacobian": jac,
            "bias_linear": bias_lin.as_slice(),
            "bias_angular": bias_ang.as_slice(),
            "forward": forward,
        }));
    }
    let mut answer = json!({ "joints": model.joint_names(), "locked": model.locked_joints, "states": out });
    if let Some(request) = input.get("solve") {
        answer["solve"] = solve_request(Arc::new(model), request)?;
    }
    Ok(answer)
}

fn solve_request(model: Arc<RobotModel>, request: &Value) -> Result<Value, String> {
    let n = model.dof();
    let rows = request.get("waypoints").and_then(Value::as_array).ok_or("solve: \"waypoints\" is not an array")?;
    let mut waypoints = Vec::with_capacity(rows.len() * n);
    for row in rows {
        let row: Vec<f64> = row.as_array().map(|r| r.iter().filter_map(Value::as_f64).collect()).unwrap_or_default();
        if row.len() != n {
            return Err(format!("solve: every waypoint needs {n} numbers"));
        }
        waypoints.extend(row);
    }
    let options = SplineOptions { parametrisation: Parametrisation::Uniform, ..Default::default() };
    let path = CubicSpline::through_waypoints(&waypoints, n, &options).map_err(|e| e.to_string())?;
    let intervals = request.get("intervals").and_then(Value::as_u64).unwrap_or(1000) as usize;
    let backend = match request.get("backend").and_then(Value::as_str).unwrap_or("reachability") {
        "socp" => Backend::Socp,
        "reachability" => Backend::Reachability,
        other => return Err(format!("solve: unknown backend \"{other}\" (socp, reachability)")),
    };
    let mut problem =
        Problem::new(Arc::new(path)).with(TorqueLimits::from_urdf(model.clone()).map_err(|e| e.to_string())?);
    if request.get("velocity_limits").and_then(Value::as_bool).unwrap_or(true) {
        problem = problem.with(urdf_velocity_limits(&model).map_err(|e| e.to_string())?);
    }
    let settings = SolveSettings { intervals, backend, refinement: None, ..Default::default() };
    let sol = solve(&problem, &settings).map_err(|e| e.to_string())?;
    Ok(json!({
        "traversal_time": sol.traversal_time,
        "solve_seconds": sol.solve_time.as_secs_f64(),
        "s": sol.s,
        "b": sol.b,
    }))
}

fn main() {
    let mut text = String::new();
    let result = std::io::stdin()
        .read_to_string(&mut text)
        .map_err(|e| e.to_string())
        .and_then(|_| serde_json::from_str::<Value>(&text).map_err(|e| format!("input is not JSON: {e}")))
        .and_then(|input| evaluate(&input));
    match result {
        Ok(v) => println!("{v}"),
        Err(e) => {
            eprintln!("robot_eval: {e}");
            std::process::exit(1);
        }
    }
}
