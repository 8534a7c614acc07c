//! Exact zero-order-hold discretisation of `M q̈ + D q̇ = τ` (full matrices) for
//! [`LinearPlant`], and the matching computed-torque controller.

use nalgebra::DMatrix;
use pvc_core::controller_computed_torque::{LinearComputedTorque, TrackingGains};
use pvc_core::plant_linear::LinearPlant;

use super::SimModelError;

fn check_square(what: &'static str, m: &DMatrix<f64>, n: usize) -> Result<(), SimModelError> {
    if m.nrows() != n || m.ncols() != n || n == 0 {
        return Err(SimModelError::Shape { what, expected: n, rows: m.nrows(), cols: m.ncols() });
    }
    Ok(())
}

fn row_major(m: &DMatrix<f64>) -> Vec<f64> {
    m.transpose().as_slice().to_vec()
}

/// `Φ = e^{A h}` (2n × 2n) and `Γ = ∫₀ʰ e^{A t} dt B` (2n × n), row-major, for the state
/// `x = (q, q̇)` of `M q̈ + D q̇ = τ`: `A = [0 I; 0 −M⁻¹D]`, `B = [0; M⁻¹]`.
///
/// Both come from one exponential of the augmented matrix `[A B; 0 0] h`, whose top blocks
/// are `[Φ Γ]` (Van Loan), computed by nalgebra's scaling-and-squaring Padé `exp`.
pub fn zero_order_hold(
    mass: &DMatrix<f64>,
    damping: &DMatrix<f64>,
    h: f64,
) -> Result<(Vec<f64>, Vec<f64>), SimModelError> {
    let n = mass.nrows();
    check_square("M", mass, n)?;
    check_square("D", damping, n)?;
    let m_inv = mass.clone().try_inverse().ok_or(SimModelError::SingularMass)?;
    let mut aug = DMatrix::zeros(3 * n, 3 * n);
    aug.view_mut((0, n), (n, n)).fill_with_identity();
    aug.view_mut((n, n), (n, n)).copy_from(&(-&m_inv * damping));
    aug.view_mut((n, 2 * n), (n, n)).copy_from(&m_inv);
    let e = (aug * h).exp();
    let phi = e.view((0, 0), (2 * n, 2 * n)).into_owned();
    let gamma = e.view((0, 2 * n), (2 * n, n)).into_owned();
    Ok((row_major(&phi), row_major(&gamma)))
}

/// The exactly discretised plant of `M q̈ + D q̇ = τ` for the period `h` (s), at rest at
/// `q0` (rad), saturating `τ` at `[tau_min, tau_max]` (N·m). For a model error, pass the
/// real robot's `M`, `D` here and the planner's to [`linear_controller`].
pub fn linear_plant(
    mass: &DMatrix<f64>,
    damping: &DMatrix<f64>,
    h: f64,
    q0: &[f64],
    tau_min: &[f64],
    tau_max: &[f64],
) -> Result<LinearPlant, SimModelError> {
    let (phi, gamma) = zero_order_hold(mass, damping, h)?;
    let plant = LinearPlant::new(&phi, &gamma, h, q0, &vec![0.0; q0.len()])?;
    Ok(plant.with_input_limits(tau_min, tau_max)?)
}

/// `τ = M (q̈_ref + K_V ė + K_P e) + D q̇` in β-form for the controller's model `M`, `D`.
pub fn linear_controller(
    mass: &DMatrix<f64>,
    damping: &DMatrix<f64>,
    gains: TrackingGains,
) -> Result<LinearComputedTorque, SimModelError> {
    let n = gains.dof();
    check_square("M", mass, n)?;
    check_square("D", damping, n)?;
    Ok(LinearComputedTorque::new(&row_major(mass), &row_major(damping), gains)?)
}
