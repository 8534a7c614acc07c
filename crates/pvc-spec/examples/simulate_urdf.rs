//! The rigid-body version of the thesis's Simulations 1–4 (§4.6) on the bundled IRB140 URDF
//! with a 5 kg payload: nominal (α = 0), internal feedback (α = 500), profile scaling
//! (α = 500, k = 50), and a payload 20 % heavier than the planner assumed (6 kg). Prints
//! T/T*, the tool error and the PVC's reasons (docs/simulations.md).
//!
//! `cargo run --release -p pvc-spec --example simulate_urdf [-- --mcap run.mcap]`: with
//! `--mcap`, Simulation 3's run is also logged (pvc-log's recorder and the 3D topics of
//! `pvc_spec::simulate_scene`, as `pvc-cli simulate --mcap` logs a run).

#[path = "../tests/urdf_problem/mod.rs"]
mod urdf_problem;

use std::path::Path;

use pvc_core::closed_loop::{NullSink, Sink, StepRecord};
use pvc_log::{Recorder, RunLog, RunSummary};
use pvc_opt::Solution;
use pvc_spec::simulate_scene::Scene;
use pvc_spec::{Nominal, SimOverrides, Spec};

type Error = Box<dyn std::error::Error>;

/// Logs a run of `spec` on `solution` to `file`, the 3D topics included.
fn log_run(spec: &Spec, solution: &Solution, file: &Path) -> Result<(), Error> {
    let setup = spec.simulation(&SimOverrides::default())?;
    let nominal = Nominal::of(solution);
    let mut log = RunLog::create(file, &spec.run_info("simulate_urdf --mcap"))?;
    let mut scene = Scene::of(&setup).ok_or("not a URDF robot")?;
    let (lo, hi) = (&setup.inputs.min, &setup.inputs.max);
    let mut rec = Recorder::new(Some(&mut log), nominal.points(), lo, hi, |r: &StepRecord| scene.record(r));
    rec.started(nominal.traversal_time, nominal.t_star(), &setup.pvc);
    let m = setup.run(&spec.path.path, &nominal, &mut rec, &mut |_| true)?;
    let failure = rec.end(&m, nominal.t_star(), nominal.sf(), setup.time_limit(&nominal));
    let (_, limiting, error) = rec.into_parts();
    if let Some(e) = error {
        return Err(e.into());
    }
    let summary = RunSummary::new(&m, nominal.t_star(), nominal.traversal_time, &limiting, failure, "N·m");
    scene.write(&mut log, &spec.path.path, &nominal)?;
    log.summary(summary.entries())?;
    log.finish()?;
    Ok(())
}

fn main() -> Result<(), Error> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mcap = match args.as_slice() {
        [] => None,
        [flag, file] if flag == "--mcap" => Some(file.clone()),
        _ => return Err("usage: simulate_urdf [--mcap run.mcap]".into()),
    };
    let runs = [
        ("Sim 1: α=0, k=0", "[simulate.pvc]\nalpha = 0.0\nk = 0.0"),
        ("Sim 2: α=500, k=0", "[simulate.pvc]\nalpha = 500.0\nk = 0.0"),
        ("Sim 3: α=500, k=50", "[simulate.pvc]\nalpha = 500.0\nk = 50.0"),
        (
            "Sim 4: Sim 3, payload 6 kg (planned 5 kg)",
            "[simulate.pvc]\nalpha = 500.0\nk = 50.0\n[simulate.plant]\npayload_mass = 1.0",
        ),
    ];
    let solution = urdf_problem::spec("").solve()?;
    println!("IRB140 URDF, {} kg payload planned: T* = {:.4} s\n", urdf_problem::PAYLOAD, solution.time_optimal);
    println!("| run | T (s) | T/T* | max tool error (mm) | max joint error (rad) | limits active | final γ | reasons (share of moving periods) |");
    println!("|---|---|---|---|---|---|---|---|");
    for (name, simulate) in runs {
        let spec = urdf_problem::spec(simulate);
        let m = spec.simulate(&solution, &mut NullSink)?;
        if let (Some(file), true) = (&mcap, name.starts_with("Sim 3")) {
            log_run(&spec, &solution, file.as_ref())?;
        }
        let reasons: Vec<String> =
            pvc_log::reason_shares(&m).iter().map(|(r, x)| format!("{r} {:.1} %", 100.0 * x)).collect();
        println!(
            "| {name} | {:.3} | {} | {:.3} | {:.2e} | {:.1} % | {:.3} | {} |",
            m.traversal_time,
            m.time_ratio.map_or("did not reach sf".into(), |r| format!("{r:.4}")),
            m.max_tcp_error_mm.unwrap_or(f64::NAN),
            m.max_joint_error,
            100.0 * m.limits_active_share,
            m.final_gamma,
            reasons.join(", ")
        );
    }
    Ok(())
}
