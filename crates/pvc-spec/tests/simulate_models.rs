//! Every model simulates through `Spec::simulate` (the CLI's and Python's loop): with no model
//! error and no noise each closed loop follows its time-optimal profile (T/T* within 0.5 %)
//! with the inputs within their limits whenever the PVC's bounds were consistent (its
//! guarantee); a heavier payload is followed at a larger tool error; bad combinations are
//! refused naming the key.

#[path = "urdf_problem/mod.rs"]
mod urdf_problem;

use std::path::Path;

use pvc_core::closed_loop::{RunMetrics, StepRecord};
use pvc_spec::simulate_plants::PlantSetup;
use pvc_spec::{SimOverrides, Spec};

fn problem(name: &str) -> Spec {
    Spec::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/problems").join(name)).expect("problem file")
}

/// Runs `spec`; returns the metrics and the largest `|τ_j| / limit_j` over the periods with
/// consistent bounds.
fn run(spec: &Spec) -> (RunMetrics, f64) {
    let solution = spec.solve().expect("solve");
    let setup = spec.simulation(&SimOverrides::default()).expect("setup");
    let (lo, hi) = (setup.inputs.min.clone(), setup.inputs.max.clone());
    let mut worst = 0.0f64;
    let mut sink = |r: &StepRecord| {
        if r.pvc.lower <= r.pvc.upper && !r.settling {
            for j in 0..r.dof {
                let ratio = if r.tau[j] >= 0.0 { r.tau[j] / hi[j] } else { r.tau[j] / lo[j] };
                worst = worst.max(ratio);
            }
        }
    };
    let m = spec.simulate(&solution, &mut sink).expect("simulate");
    (m, worst)
}

fn assert_follows(name: &str, m: &RunMetrics, worst: f64) {
    let ratio = m.time_ratio.expect("reached the end");
    assert!((ratio - 1.0).abs() < 0.005, "{name}: T/T* = {ratio}");
    assert!(worst <= 1.0 + 1e-9, "{name}: max |τ|/τmax = {worst} with consistent bounds");
}

#[test]
fn a_kinematic_only_problem_runs_as_double_integrators_on_its_profile() {
    let spec = problem("sim_kinematic.toml");
    let setup = spec.simulation(&SimOverrides::default()).unwrap();
    assert!(matches!(setup.plant, PlantSetup::DoubleIntegrator { .. }));
    assert_eq!(setup.inputs.max, vec![2.0, 3.0, 4.0], "the acceleration limits bound the PVC");
    let (m, worst) = run(&spec);
    assert_follows("double integrator", &m, worst);
}

#[test]
fn a_coupled_linear_model_runs_exactly_discretised_on_its_profile() {
    let spec = problem("sim_linear.toml");
    assert!(matches!(spec.simulation(&SimOverrides::default()).unwrap().plant, PlantSetup::Linear { .. }));
    let (m, worst) = run(&spec);
    assert_follows("linear", &m, worst);
}

#[test]
fn the_urdf_robot_follows_its_profile_and_a_heavier_payload_costs_tool_accuracy() {
    let (nominal, worst) = run(&urdf_problem::spec("[simulate.pvc]\nalpha = 500.0"));
    assert_follows("URDF robot", &nominal, worst);
    let tool = nominal.max_tcp_error_mm.expect("the URDF tool error");
    assert!(tool < 0.5, "nominal tool error {tool} mm");
    let heavy = urdf_problem::spec("[simulate.pvc]\nalpha = 500.0\nk = 50.0\n[simulate.plant]\npayload_mass = 1.0");
    let (m, _) = run(&heavy);
    assert!(m.reached_end(), "the heavier payload still reaches the end");
    let heavy_tool = m.max_tcp_error_mm.unwrap();
    assert!(heavy_tool > 5.0 * tool && heavy_tool < 10.0, "tool error {heavy_tool} mm (nominal {tool} mm)");
}

fn refused(spec: &Spec) -> String {
    spec.simulation(&SimOverrides::default()).unwrap_err().to_string()
}

#[test]
fn keys_that_do_not_fit_the_model_are_refused_by_name() {
    let kin = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/problems/sim_kinematic.toml"))
        .unwrap();
    let with = |extra: &str| Spec::parse(&format!("{kin}\n{extra}"), Path::new("p.toml")).unwrap();
    let e = refused(&with("[simulate.plant]\npayload_mass = 2.0"));
    assert!(e.contains("`simulate.plant.payload_mass`") && e.contains("URDF robot"), "{e}");
    let e = refused(&with("[simulate.controller]\nki = [1.0]"));
    assert!(e.contains("`simulate.controller.ki`") && e.contains("bandwidth"), "{e}");
    let no_accel =
        kin.replace("[[constraint]]\nkind = \"acceleration_limits\"\nmax = [2.0, 3.0, 4.0]        # rad/s²", "");
    let e = refused(&Spec::parse(&no_accel, Path::new("p.toml")).unwrap());
    assert!(e.contains("`constraint`") && e.contains("acceleration_limits"), "{e}");
    let lin = problem("sim_linear.toml");
    let mut t = lin.tables.clone();
    t.simulate.plant.gain_factor = Some(vec![0.8]);
    let e = pvc_spec::simulate::setup(
        &t.simulate,
        &SimOverrides::default(),
        &lin.lowered,
        3,
        &pvc_spec::check::Checker::arguments(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("simulate.plant.gain_factor") && e.contains("mass_factor"), "{e}");
    let mut robot = urdf_problem::spec("");
    robot.path = problem("sim_linear.toml").path; // a 3-joint path for a 6-joint robot
    let e = refused(&robot);
    assert!(e.contains("`constraint`") && e.contains("6 joints, the path 3"), "{e}");
}
