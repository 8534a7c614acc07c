//! The exact ZOH of `M q̈ + D q̇ = τ` with full matrices (`zero_order_hold`, nalgebra's
//! matrix exponential) against independent solutions: the modal closed form for symmetric
//! positive definite `M` and symmetric `D` (the system decouples into `z̈ + λ ż = w`), and a
//! fine RK4 written here for a non-symmetric `D`.

use nalgebra::{DMatrix, DVector};
use pvc_core::plant::Plant;
use pvc_opt::sim_models::{linear_plant, zero_order_hold, SimModelError};

const H: f64 = 0.004;

fn mass() -> DMatrix<f64> {
    DMatrix::from_row_slice(3, 3, &[2.0, 0.4, -0.2, 0.4, 1.5, 0.3, -0.2, 0.3, 1.0])
}

fn state_after(
    mass: &DMatrix<f64>,
    damping: &DMatrix<f64>,
    q0: &[f64],
    qd0: &[f64],
    tau: &[f64],
    steps: usize,
) -> Vec<f64> {
    let (phi, gamma) = zero_order_hold(mass, damping, H).unwrap();
    let mut plant = pvc_core::plant_linear::LinearPlant::new(&phi, &gamma, H, q0, qd0).unwrap();
    for _ in 0..steps {
        plant.step(tau, H);
    }
    let (mut q, mut qd) = (vec![0.0; 3], vec![0.0; 3]);
    plant.state(&mut q, &mut qd);
    q.extend(qd);
    q
}

#[test]
fn zoh_matches_the_modal_closed_form_for_symmetric_full_matrices() {
    // M = L Lᵀ; with S = L⁻¹ D L⁻ᵀ = V Λ Vᵀ, z = Vᵀ Lᵀ q obeys z̈ + Λ ż = Vᵀ L⁻¹ τ
    let m = mass();
    let d = DMatrix::from_row_slice(3, 3, &[1.0, 0.3, 0.1, 0.3, 0.8, -0.2, 0.1, -0.2, 0.6]);
    let l = m.clone().cholesky().unwrap().l();
    let l_inv = l.clone().try_inverse().unwrap();
    let eig = (&l_inv * &d * l_inv.transpose()).symmetric_eigen();
    let (v, lambda) = (eig.eigenvectors, eig.eigenvalues);
    assert!(lambda.iter().all(|&x| x > 0.0));
    let (q0, qd0, tau) = ([0.1, -0.2, 0.3], [0.5, 0.0, -0.4], [1.0, -2.0, 0.5]);
    let steps = 250;
    let t = steps as f64 * H;
    let to_modal = v.transpose() * l.transpose();
    let z0 = &to_modal * DVector::from_column_slice(&q0);
    let zd0 = &to_modal * DVector::from_column_slice(&qd0);
    let w = v.transpose() * &l_inv * DVector::from_column_slice(&tau);
    // z(t) = z0 + (w/λ) t + (ż0 − w/λ)(1 − e^{−λt})/λ,  ż(t) = w/λ + (ż0 − w/λ) e^{−λt}
    let z = DVector::from_fn(3, |i, _| {
        let (lam, vinf) = (lambda[i], w[i] / lambda[i]);
        z0[i] + vinf * t + (zd0[i] - vinf) * (1.0 - (-lam * t).exp()) / lam
    });
    let zd = DVector::from_fn(3, |i, _| w[i] / lambda[i] + (zd0[i] - w[i] / lambda[i]) * (-lambda[i] * t).exp());
    let from_modal = to_modal.try_inverse().unwrap();
    let (q, qd) = (&from_modal * z, &from_modal * zd);
    let x = state_after(&m, &d, &q0, &qd0, &tau, steps);
    for j in 0..3 {
        assert!((x[j] - q[j]).abs() < 1e-11, "q{}: {} vs {}", j + 1, x[j], q[j]);
        assert!((x[3 + j] - qd[j]).abs() < 1e-11, "q̇{}: {} vs {}", j + 1, x[3 + j], qd[j]);
    }
}

#[test]
fn zoh_matches_a_fine_rk4_for_a_non_symmetric_damping() {
    let m = mass();
    let d = DMatrix::from_row_slice(3, 3, &[0.9, -0.5, 0.2, 0.4, 0.7, 0.0, -0.3, 0.1, 0.5]);
    let m_inv = m.clone().try_inverse().unwrap();
    let (q0, qd0, tau) = ([0.0, 0.2, -0.1], [0.0, 1.0, 0.3], [0.5, 0.5, -1.0]);
    let tau_v = DVector::from_column_slice(&tau);
    let f = |qd: &DVector<f64>| &m_inv * (&tau_v - &d * qd);
    let (mut q, mut qd) = (DVector::from_column_slice(&q0), DVector::from_column_slice(&qd0));
    let steps = 250;
    let dt = H / 200.0;
    for _ in 0..steps * 200 {
        let (k1q, k1v) = (qd.clone(), f(&qd));
        let (k2q, k2v) = (&qd + &k1v * (0.5 * dt), f(&(&qd + &k1v * (0.5 * dt))));
        let (k3q, k3v) = (&qd + &k2v * (0.5 * dt), f(&(&qd + &k2v * (0.5 * dt))));
        let (k4q, k4v) = (&qd + &k3v * dt, f(&(&qd + &k3v * dt)));
        q += (k1q + k2q * 2.0 + k3q * 2.0 + k4q) * (dt / 6.0);
        qd += (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (dt / 6.0);
    }
    let x = state_after(&m, &d, &q0, &qd0, &tau, steps);
    for j in 0..3 {
        assert!((x[j] - q[j]).abs() < 1e-11, "q{}: {} vs {}", j + 1, x[j], q[j]);
        assert!((x[3 + j] - qd[j]).abs() < 1e-11, "q̇{}: {} vs {}", j + 1, x[3 + j], qd[j]);
    }
}

#[test]
fn a_singular_mass_or_a_wrong_shape_is_refused() {
    let z = DMatrix::zeros(2, 2);
    assert_eq!(zero_order_hold(&z, &z, H).unwrap_err(), SimModelError::SingularMass);
    let e = zero_order_hold(&mass(), &z, H).unwrap_err();
    assert!(matches!(e, SimModelError::Shape { what: "D", expected: 3, rows: 2, cols: 2 }), "{e:?}");
    assert!(e.to_string().contains("D: expected a 3×3 matrix"), "{e}");
    let ok = linear_plant(&mass(), &DMatrix::zeros(3, 3), H, &[0.0; 3], &[-1.0; 3], &[1.0; 3]);
    assert!(ok.is_ok());
}
