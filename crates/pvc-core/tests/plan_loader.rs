//! The plan loader against a second writer (tests/common/plan_bytes.rs, written from
//! docs/plan-format.md): a valid file reads back exactly; every truncation, every single
//! flipped byte, a wrong version and values breaking their rules are refused with the error
//! that names them; random and mutated bytes (seeded) never panic.

use pvc_core::path::PathEval;
use pvc_core::plan::format::crc32;
use pvc_core::plan::{ModelKind, Plan, PlanError, PlanModel};
use pvc_core::rng::Rng;

#[path = "common/plan_bytes.rs"]
mod plan_bytes;
use plan_bytes::{crc32_bitwise, encode, line_plan, PlanParts};

fn sample() -> PlanParts {
    line_plan(&[0.1, -0.2, 0.3], &[0.5, 1.0, -0.25], &[2.0, 3.0, 1.0], 11)
}

#[test]
fn a_plan_from_the_second_writer_reads_back_exactly() {
    let parts = sample();
    let bytes = encode(&parts);
    let plan = Plan::parse(&bytes).expect("valid plan");
    let sum = plan.summary();
    assert_eq!((sum.dof, sum.segments, sum.profile_points, sum.model), (3, 1, 11, ModelKind::JointAcceleration));
    assert_eq!((sum.s_range, sum.bytes, sum.traversal_time), ((0.0, 1.0), bytes.len(), parts.traversal_time));
    let mut storage = vec![0.0; plan.storage_len()];
    let view = plan.decode(&mut storage).unwrap();
    assert_eq!(view.path.breaks(), &parts.breaks[..]);
    assert_eq!(view.path.coeffs(), &parts.coeffs[..]);
    let (s, v1, v2) = view.profile.tables();
    assert_eq!((s, v1, v2), (&parts.s[..], &parts.v1[..], &parts.v2[..]));
    match view.model {
        PlanModel::JointAcceleration { qdd_min, qdd_max } => {
            assert_eq!((qdd_min, qdd_max), (&parts.model[0][..], &parts.model[1][..]))
        }
        other => panic!("wrong model {other:?}"),
    }
    // the path evaluates to q0 + s d
    let (mut q, mut dq, mut ddq) = ([0.0; 3], [0.0; 3], [0.0; 3]);
    view.path.eval(0.5, &mut q, &mut dq, &mut ddq);
    assert_eq!(q, [0.1 + 0.5 * 0.5, -0.2 + 0.5, 0.3 - 0.5 * 0.25]);
}

#[test]
fn the_loader_crc_agrees_with_a_bitwise_crc() {
    let mut rng = Rng::seed(7);
    for len in [0, 1, 7, 64, 1000] {
        let bytes: Vec<u8> = (0..len).map(|_| rng.next_u64() as u8).collect();
        assert_eq!(crc32(&bytes), crc32_bitwise(&bytes), "len {len}");
    }
}

#[test]
fn every_truncation_is_refused() {
    let bytes = encode(&sample());
    for len in 0..bytes.len() {
        match Plan::parse(&bytes[..len]) {
            Err(PlanError::Truncated { len: l, need }) => {
                assert_eq!(l, len);
                assert!(need > len as u64);
            }
            // under 8 bytes the magic cannot match: refused as truncated first
            other => panic!("length {len}: {other:?}"),
        }
    }
    let mut longer = bytes.clone();
    longer.push(0);
    assert!(matches!(Plan::parse(&longer), Err(PlanError::TrailingBytes { .. })));
}

#[test]
fn every_flipped_byte_is_refused() {
    let bytes = encode(&sample());
    for i in 0..bytes.len() {
        for flip in [0x01u8, 0x80, 0xFF] {
            let mut bad = bytes.clone();
            bad[i] ^= flip;
            assert!(Plan::parse(&bad).is_err(), "byte {i} ^ {flip:#x} accepted");
        }
    }
}

#[test]
fn wrong_magic_and_version_are_named() {
    let bytes = encode(&sample());
    let mut bad = bytes.clone();
    bad[0] = b'X';
    assert_eq!(Plan::parse(&bad).unwrap_err(), PlanError::BadMagic);
    let mut v2 = bytes.clone();
    v2[8] = 2;
    assert_eq!(Plan::parse(&v2).unwrap_err(), PlanError::UnsupportedVersion { found: 2 });
    assert_eq!(
        PlanError::UnsupportedVersion { found: 2 }.to_string(),
        "plan format version 2 is not supported (this build reads version 1)"
    );
    let mut payload = bytes.clone();
    let last = payload.len() - 1;
    payload[last] ^= 1;
    assert!(matches!(Plan::parse(&payload), Err(PlanError::Checksum { part: "payload", .. })));
}

#[test]
fn values_that_break_their_rules_are_named_with_their_index() {
    let mut parts = sample();
    parts.s[4] = parts.s[3];
    let err = Plan::parse(&encode(&parts)).unwrap_err();
    assert!(matches!(err, PlanError::Value { array: "s", index: 4, .. }), "{err:?}");
    let mut parts = sample();
    parts.v1[2] = -1.0;
    assert!(matches!(Plan::parse(&encode(&parts)), Err(PlanError::Value { array: "v1", index: 2, .. })));
    let mut parts = sample();
    parts.coeffs[5] = f64::NAN;
    assert!(matches!(Plan::parse(&encode(&parts)), Err(PlanError::Value { array: "coeffs", index: 5, .. })));
    let mut parts = sample();
    parts.model[1][2] = -5.0;
    let err = Plan::parse(&encode(&parts)).unwrap_err();
    assert!(matches!(err, PlanError::Value { array: "qdd_max", index: 2, .. }), "{err:?}");
    let mut parts = sample();
    *parts.s.last_mut().unwrap() = 0.99;
    assert!(matches!(Plan::parse(&encode(&parts)), Err(PlanError::Value { array: "s", index: 10, .. })));
    let mut parts = sample();
    parts.dof = 13;
    assert!(matches!(Plan::parse(&encode(&parts)), Err(PlanError::Header { field: "dof", value: 13, .. })));
    let mut parts = sample();
    parts.model_kind = 3;
    assert!(matches!(Plan::parse(&encode(&parts)), Err(PlanError::Header { field: "model_kind", value: 3, .. })));
    let mut parts = sample();
    parts.traversal_time = f64::INFINITY;
    assert!(matches!(Plan::parse(&encode(&parts)), Err(PlanError::Time { field: "traversal_time", .. })));
}

#[test]
fn a_count_beyond_its_limit_is_refused_before_any_size_is_used() {
    // a header claiming u32::MAX segments over a short payload, with valid CRCs
    let mut bytes = encode(&sample());
    bytes[20..24].copy_from_slice(&u32::MAX.to_le_bytes());
    let crc = crc32(&bytes[..60]);
    bytes[60..64].copy_from_slice(&crc.to_le_bytes());
    let err = Plan::parse(&bytes).unwrap_err();
    assert!(matches!(err, PlanError::Header { field: "segments", .. }), "{err:?}");
}

#[test]
fn decode_refuses_short_storage() {
    let bytes = encode(&sample());
    let plan = Plan::parse(&bytes).unwrap();
    let mut storage = vec![0.0; plan.storage_len() - 1];
    assert_eq!(
        plan.decode(&mut storage).unwrap_err(),
        PlanError::Storage { need: plan.storage_len(), got: storage.len() }
    );
}

#[test]
fn random_and_mutated_bytes_never_panic() {
    let good = encode(&sample());
    let mut rng = Rng::seed(20261217);
    let mut accepted = 0;
    for round in 0..20_000 {
        let bytes: Vec<u8> = if round % 2 == 0 {
            let len = (rng.next_u64() % 600) as usize;
            let mut b: Vec<u8> = (0..len).map(|_| rng.next_u64() as u8).collect();
            if len >= 8 && round % 4 == 0 {
                b[..8].copy_from_slice(b"PVCPLAN\0");
            }
            b
        } else {
            let mut b = good.clone();
            for _ in 0..1 + rng.next_u64() % 4 {
                let i = (rng.next_u64() as usize) % b.len();
                b[i] = rng.next_u64() as u8;
            }
            // sometimes repair the CRCs, so that the value checks see the mutation
            if round % 3 == 0 {
                let payload_crc = crc32(&b[64..]);
                b[56..60].copy_from_slice(&payload_crc.to_le_bytes());
                let header_crc = crc32(&b[..60]);
                b[60..64].copy_from_slice(&header_crc.to_le_bytes());
            }
            b
        };
        if let Ok(plan) = Plan::parse(&bytes) {
            let mut storage = vec![0.0; plan.storage_len()];
            let view = plan.decode(&mut storage).expect("a parsed plan decodes");
            let (mut q, mut dq, mut ddq) = ([0.0; 12], [0.0; 12], [0.0; 12]);
            view.path.eval(0.5, &mut q, &mut dq, &mut ddq);
            accepted += 1;
        }
    }
    // mutations that keep every rule (a coefficient changed, CRCs repaired) are valid plans
    assert!(accepted > 0);
}
