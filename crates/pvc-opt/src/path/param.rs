//! The path parameter `s_k ∈ [0, 1]` of each sample of a noisy recording: chord length
//! between anchors a few noise deviations apart, projection between anchors, isotonic
//! regression. The method and why are in the docs of the public `fit` module (section 1).
//! `r = 0` gives plain chord length through every sample.

use super::PathError;

/// Standard deviation of the sensor noise of each joint (rad), estimated from second
/// differences (the `fit` module's docs, section 1). Zero for fewer than 3 samples or data with no
/// nonzero second difference.
pub(crate) fn noise_std(samples: &[f64], dof: usize) -> Vec<f64> {
    let n = samples.len() / dof;
    let mut d2 = Vec::with_capacity(n.saturating_sub(2));
    (0..dof)
        .map(|j| {
            d2.clear();
            let q = |i: usize| samples[i * dof + j];
            // an exact zero is a held value (a logger repeating samples), not noise
            d2.extend((1..n.saturating_sub(1)).map(|k| (q(k + 1) - 2.0 * q(k) + q(k - 1)).abs()).filter(|&d| d != 0.0));
            if d2.is_empty() {
                return 0.0;
            }
            let mid = d2.len() / 2;
            let (_, median, _) = d2.select_nth_unstable_by(mid, f64::total_cmp);
            1.4826 * *median / 6f64.sqrt()
        })
        .collect()
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt()
}

/// The parameter of every sample (the `fit` module's docs, section 1), non-decreasing from 0 to 1, given the ball
/// radius `r` (rad) of the anchors. [`PathError::NoMotion`] when no sample lies farther than `r`
/// from the first (with `r = 0`: all samples equal).
pub(crate) fn recording_parameters(samples: &[f64], dof: usize, r: f64) -> Result<Vec<f64>, PathError> {
    let n = samples.len() / dof;
    let row = |k: usize| &samples[k * dof..(k + 1) * dof];
    let mut s = vec![0.0; n];
    let (mut anchor, mut s_anchor, mut moved) = (0, 0.0, false);
    for k in 1..n {
        let chord = distance(row(k), row(anchor));
        let last = k + 1 == n;
        moved |= chord > r;
        if chord > r || (last && chord > 0.0) {
            s[k] = s_anchor + chord;
            project_between(samples, dof, anchor, k, &mut s);
            (anchor, s_anchor) = (k, s[k]);
        }
    }
    // samples after the last anchor stood where it was (within 0 of it)
    s[anchor + 1..].iter_mut().for_each(|x| *x = s_anchor);
    // never leaving the noise ball around the first sample is standing still, noisily
    if s_anchor <= 0.0 || !moved {
        return Err(PathError::NoMotion { samples: n });
    }
    isotonic(&mut s);
    let (lo, hi) = (s[0], s[n - 1]);
    s.iter_mut().for_each(|x| *x = ((*x - lo) / (hi - lo)).clamp(0.0, 1.0));
    (s[0], s[n - 1]) = (0.0, 1.0);
    Ok(s)
}

/// `s` of the samples strictly between anchors `a` and `b` (whose `s` are set): projection
/// on the chord, clamped to it.
fn project_between(samples: &[f64], dof: usize, a: usize, b: usize, s: &mut [f64]) {
    let (qa, qb) = (&samples[a * dof..(a + 1) * dof], &samples[b * dof..(b + 1) * dof]);
    let length = s[b] - s[a];
    for k in a + 1..b {
        let qk = &samples[k * dof..(k + 1) * dof];
        let along: f64 = (0..dof).map(|j| (qk[j] - qa[j]) * (qb[j] - qa[j])).sum::<f64>() / length;
        s[k] = s[a] + along.clamp(0.0, length);
    }
}

/// Replaces `y` by its least-squares non-decreasing fit (pool adjacent violators, O(n)).
fn isotonic(y: &mut [f64]) {
    // blocks of (mean, count), merged while the last two are out of order
    let mut blocks: Vec<(f64, usize)> = Vec::with_capacity(y.len());
    for &v in y.iter() {
        blocks.push((v, 1));
        while blocks.len() >= 2 && blocks[blocks.len() - 2].0 > blocks[blocks.len() - 1].0 {
            let (m2, c2) = blocks.pop().unwrap_or((0.0, 0));
            let (m1, c1) = blocks.pop().unwrap_or((0.0, 0));
            let c = c1 + c2;
            blocks.push(((m1 * c1 as f64 + m2 * c2 as f64) / c as f64, c));
        }
    }
    let mut k = 0;
    for (mean, count) in blocks {
        y[k..k + count].iter_mut().for_each(|x| *x = mean);
        k += count;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn isotonic_regression_pools_violators_into_their_mean() {
        let mut y = [0.0, 2.0, 1.0, 3.0, 2.5, 2.5, 5.0];
        isotonic(&mut y);
        assert_eq!(y, [0.0, 1.5, 1.5, 8.0 / 3.0, 8.0 / 3.0, 8.0 / 3.0, 5.0]);
    }

    #[test]
    fn noise_estimate_recovers_the_standard_deviation_of_white_noise() {
        // deterministic pseudo-noise: a scrambled sequence with a known sample deviation
        let mut x: u64 = 7;
        let mut noise = Vec::new();
        for _ in 0..20000 {
            // sum of 12 uniforms − 6: approximately standard normal
            let mut acc = -6.0;
            for _ in 0..12 {
                x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                acc += (x >> 11) as f64 / (1u64 << 53) as f64;
            }
            noise.push(acc);
        }
        let samples: Vec<f64> =
            noise.iter().enumerate().map(|(k, e)| 0.3 * (k as f64 * 1e-3).sin() + 1e-4 * e).collect();
        let sigma = noise_std(&samples, 1)[0];
        assert!((sigma / 1e-4 - 1.0).abs() < 0.03, "sigma = {sigma}");
    }

    #[test]
    fn a_pause_adds_no_path_length() {
        // 1 joint: ramp 0 → 1 in 100 samples, hold 500 samples with noise, ramp 1 → 2
        let mut q: Vec<f64> = (0..100).map(|k| k as f64 / 100.0).collect();
        q.extend((0..500).map(|k| 1.0 + if k % 2 == 0 { 1e-4 } else { -1e-4 }));
        q.extend((0..=100).map(|k| 1.0 + k as f64 / 100.0));
        let s = recording_parameters(&q, 1, 5e-4).unwrap();
        // the hold sits at mid-path, within the deadband, whatever its 500 samples
        assert!(s[100..600].iter().all(|&x| (x - 0.5).abs() < 1e-3), "{:?}", &s[98..103]);
        assert!(s.windows(2).all(|w| w[1] >= w[0]));
    }
}
