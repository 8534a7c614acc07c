//! A second, deliberately plain writer of plan files for the loader's tests, written from
//! docs/plan-format.md (not from `pvc_opt::plan_writer`), with a CRC-32 computed bit by bit.
#![allow(dead_code)]

/// CRC-32/ISO-HDLC bit by bit (no table), for an independent check of the loader's.
pub fn crc32_bitwise(bytes: &[u8]) -> u32 {
    let mut c = 0xFFFF_FFFFu32;
    for &b in bytes {
        c ^= u32::from(b);
        for _ in 0..8 {
            c = if c & 1 == 1 { (c >> 1) ^ 0xEDB8_8320 } else { c >> 1 };
        }
    }
    !c
}

/// What goes into a plan.
pub struct PlanParts {
    pub dof: usize,
    pub breaks: Vec<f64>,
    pub coeffs: Vec<f64>,
    pub s: Vec<f64>,
    pub v1: Vec<f64>,
    pub v2: Vec<f64>,
    /// 1 = joint models (K, T, u_min, u_max), 2 = joint acceleration (qdd_min, qdd_max).
    pub model_kind: u16,
    pub model: Vec<Vec<f64>>,
    pub traversal_time: f64,
    pub time_optimal: f64,
}

/// The bytes of docs/plan-format.md for `p`.
pub fn encode(p: &PlanParts) -> Vec<u8> {
    let mut payload = Vec::new();
    let arrays = [&p.breaks, &p.coeffs, &p.s, &p.v1, &p.v2];
    for a in arrays.into_iter().chain(p.model.iter()) {
        for x in a {
            payload.extend_from_slice(&x.to_le_bytes());
        }
    }
    let mut h = Vec::with_capacity(64);
    h.extend_from_slice(b"PVCPLAN\0");
    h.extend_from_slice(&1u16.to_le_bytes());
    h.extend_from_slice(&64u16.to_le_bytes());
    h.extend_from_slice(&0u32.to_le_bytes());
    h.extend_from_slice(&(p.dof as u32).to_le_bytes());
    h.extend_from_slice(&((p.breaks.len() - 1) as u32).to_le_bytes());
    h.extend_from_slice(&(p.s.len() as u32).to_le_bytes());
    h.extend_from_slice(&p.model_kind.to_le_bytes());
    h.extend_from_slice(&0u16.to_le_bytes());
    h.extend_from_slice(&p.traversal_time.to_le_bytes());
    h.extend_from_slice(&p.time_optimal.to_le_bytes());
    h.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    h.extend_from_slice(&crc32_bitwise(&payload).to_le_bytes());
    let crc = crc32_bitwise(&h);
    h.extend_from_slice(&crc.to_le_bytes());
    h.extend_from_slice(&payload);
    h
}

/// Rest-to-rest on the line `q = q0 + s d`, `s ∈ [0, 1]`, for a double integrator per joint
/// with `|q̈_j| ≤ a_j`: the time-optimal profile is `σ̈ = ±A`, `A = min_j a_j/|d_j|`, switching
/// at `s = 1/2`, so `b = v1² = 2A min(s, 1 − s)` is piecewise linear (exact on a grid through
/// 1/2) and `T = 2 √(1/A)`. `points` is odd.
pub fn line_plan(q0: &[f64], d: &[f64], a: &[f64], points: usize) -> PlanParts {
    let dof = q0.len();
    let accel = (0..dof).map(|j| a[j] / d[j].abs()).fold(f64::INFINITY, f64::min);
    let s: Vec<f64> = (0..points).map(|i| i as f64 / (points - 1) as f64).collect();
    let v1: Vec<f64> = s.iter().map(|&x| (2.0 * accel * x.min(1.0 - x)).max(0.0).sqrt()).collect();
    let v2: Vec<f64> = s.iter().map(|&x| if x < 0.5 { accel } else { -accel }).collect();
    let coeffs = (0..dof).flat_map(|j| [q0[j], d[j], 0.0, 0.0]).collect();
    let t = 2.0 * (1.0 / accel).sqrt();
    PlanParts {
        dof,
        breaks: vec![0.0, 1.0],
        coeffs,
        s,
        v1,
        v2,
        model_kind: 2,
        model: vec![a.iter().map(|x| -x).collect(), a.to_vec()],
        traversal_time: t,
        time_optimal: t,
    }
}
