//! A plan written by pvc-opt's writer read back by another implementation: Python's
//! standard library (`struct`, `zlib.crc32`), following docs/plan-format.md alone. It checks
//! both CRCs and prints the header and a few values, which must equal the Rust side's.

use std::process::Command;

use pvc_core::path::PathEval;
use pvc_core::plan::Plan;

const READER: &str = r#"
import struct, sys, zlib
b = open(sys.argv[1], "rb").read()
assert b[:8] == b"PVCPLAN\0" and struct.unpack_from("<H", b, 8)[0] == 1
n, m, P, kind = struct.unpack_from("<IIIH", b, 16)
T, Tstar, plen = struct.unpack_from("<ddQ", b, 32)
assert len(b) == 64 + plen
assert zlib.crc32(b[:60]) == struct.unpack_from("<I", b, 60)[0], "header crc"
assert zlib.crc32(b[64:]) == struct.unpack_from("<I", b, 56)[0], "payload crc"
v = struct.unpack_from(f"<{plen // 8}d", b, 64)
coeffs = v[m + 1 : m + 1 + 4 * m * n]
prof = v[m + 1 + 4 * m * n :]
s, v1 = prof[:P], prof[P : 2 * P]
model = prof[3 * P :]
# q1(s = breaks[0]) = c0 of segment 0, joint 0; v1 at the middle node; K and u_max of q1
print(n, m, P, kind, repr(T), repr(coeffs[0]), repr(v1[P // 2]), repr(model[0]), repr(model[3 * n]))
"#;

#[test]
fn python_reads_a_written_plan_as_documented() {
    let bytes = pvc_driver_example::plans::line_plan(40).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("line.plan");
    std::fs::write(&file, &bytes).unwrap();
    let out = Command::new("python3").arg("-c").arg(READER).arg(&file).output().expect("python3 runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let printed = String::from_utf8(out.stdout).unwrap();
    let plan = Plan::parse(&bytes).unwrap();
    let mut storage = vec![0.0; plan.storage_len()];
    let view = plan.decode(&mut storage).unwrap();
    let sum = view.summary;
    let (mut q, mut dq, mut ddq) = ([0.0; 6], [0.0; 6], [0.0; 6]);
    view.path.eval(0.0, &mut q, &mut dq, &mut ddq);
    let (_, v1, _) = view.profile.tables();
    let (k, u_max) = match view.model {
        pvc_core::plan::PlanModel::JointModels { k, u_max, .. } => (k[0], u_max[0]),
        other => panic!("{other:?}"),
    };
    // Python's repr of a float is the shortest round-trip text, as Rust's Debug
    let rust = format!(
        "{} {} {} 1 {:?} {:?} {:?} {:?} {:?}",
        sum.dof,
        sum.segments,
        sum.profile_points,
        sum.traversal_time,
        q[0],
        v1[sum.profile_points / 2],
        k,
        u_max
    );
    assert_eq!(printed.trim(), rust);
}
