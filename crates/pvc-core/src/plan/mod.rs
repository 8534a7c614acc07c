//! Plan files: everything the online side needs from the planner, in one checked byte slice
//! (layout in [`format`](mod@format) and docs/plan-format.md).
//!
//! A plan holds the path (a piecewise cubic, [`CubicSplineRef`]'s layout), the profile
//! tables `s, v1, v2` ([`Profile`]), the model and limits the PVC's bounds and the
//! feed-forward need ([`PlanModel`]), and the traversal times. Units are SI and radians.
//!
//! Loading is two calls and allocates nothing:
//!
//! 1. [`Plan::parse`] checks the bytes (magic, version, sizes against documented limits
//!    before any use, both CRC-32s, every value: finite, increasing, in range) and keeps only
//!    the borrowed slice and its header;
//! 2. [`Plan::decode`] copies the values into `f64` storage the caller owns (a static array
//!    on a microcontroller, a `Vec` made once at start-up in a driver) and hands out borrowed
//!    views into it.
//!
//! Why two: a `&[u8]` (from `include_bytes!`, a file, a network buffer) has no alignment
//! guarantee, so it cannot be viewed as `&[f64]` without `unsafe`; every read here is a
//! little-endian, alignment-independent byte read.
//!
//! Not here: writing plans (`pvc_opt::plan_writer`), files and I/O.
//!
//! ```
//! # fn demo(bytes: &[u8]) -> Result<(), pvc_core::plan::PlanError> {
//! use pvc_core::plan::Plan;
//! let plan = Plan::parse(bytes)?;
//! let mut storage = vec![0.0; plan.storage_len()];
//! let view = plan.decode(&mut storage)?;
//! let (s0, sf) = view.profile.s_range();
//! # let _ = (s0, sf); Ok(()) }
//! ```

pub mod format;

use core::fmt;

use crate::path::CubicSplineRef;
use crate::profile::Profile;
use crate::MAX_DOF;
pub use format::ModelKind;
use format::{offset, read_f64, read_u16, read_u32, read_u64, HEADER_LEN, MAGIC, VERSION};

/// Why a plan was refused. Joints are named `q1…qn` and array entries from 0 in messages.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PlanError {
    /// Fewer bytes than the header, or than the header says the file holds.
    Truncated {
        /// Bytes given.
        len: usize,
        /// Bytes needed.
        need: u64,
    },
    /// More bytes than the header says the file holds.
    TrailingBytes {
        /// Bytes given.
        len: usize,
        /// Bytes the header accounts for.
        expected: u64,
    },
    /// The first eight bytes are not `PVCPLAN\0`: not a plan file.
    BadMagic,
    /// A format version this build does not read.
    UnsupportedVersion {
        /// Version in the file.
        found: u16,
    },
    /// A header CRC or payload CRC does not match: the file is corrupted.
    Checksum {
        /// `"header"` or `"payload"`.
        part: &'static str,
        /// CRC stored in the file.
        stored: u32,
        /// CRC of the bytes read.
        computed: u32,
    },
    /// A header field out of its range (a count beyond its documented limit, an unknown model
    /// kind, a non-zero reserved field).
    Header {
        /// Field name as in docs/plan-format.md.
        field: &'static str,
        /// The value read.
        value: u64,
        /// The rule, in words.
        rule: &'static str,
    },
    /// A payload value breaks its rule.
    Value {
        /// Array name as in docs/plan-format.md (`breaks`, `coeffs`, `s`, `v1`, `K`, …).
        array: &'static str,
        /// Entry index in the array, from 0.
        index: usize,
        /// The value read.
        value: f64,
        /// The rule, in words.
        rule: &'static str,
    },
    /// A header time (`T`, `T*`) not finite and positive.
    Time {
        /// Field name.
        field: &'static str,
        /// The value read.
        value: f64,
    },
    /// [`Plan::decode`] was given less storage than [`Plan::storage_len`].
    Storage {
        /// Values needed.
        need: usize,
        /// Values given.
        got: usize,
    },
}

impl fmt::Display for PlanError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::Truncated { len, need } => write!(f, "plan truncated: {len} bytes, the header needs {need}"),
            Self::TrailingBytes { len, expected } => {
                write!(f, "plan has {len} bytes, the header accounts for {expected}: trailing bytes")
            }
            Self::BadMagic => f.write_str("not a plan file (the first 8 bytes are not \"PVCPLAN\\0\")"),
            Self::UnsupportedVersion { found } => {
                write!(f, "plan format version {found} is not supported (this build reads version {VERSION})")
            }
            Self::Checksum { part, stored, computed } => {
                write!(f, "plan {part} corrupted: CRC-32 stored {stored:#010x}, computed {computed:#010x}")
            }
            Self::Header { field, value, rule } => write!(f, "plan header `{field}` = {value}: expected {rule}"),
            Self::Value { array, index, value, rule } => {
                write!(f, "plan array `{array}` entry {index} = {value:e}: expected {rule}")
            }
            Self::Time { field, value } => write!(f, "plan header `{field}` = {value:e} s: expected finite > 0"),
            Self::Storage { need, got } => write!(f, "plan decode: storage for {got} values, the plan needs {need}"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for PlanError {}

/// What a plan's header says, after checking.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanSummary {
    /// Format version.
    pub version: u16,
    /// Number of joints `n` (1..=[`MAX_DOF`]).
    pub dof: usize,
    /// Number of spline segments `m`.
    pub segments: usize,
    /// Number of profile points `P` (grid intervals `P − 1`).
    pub profile_points: usize,
    /// What the model block holds.
    pub model: ModelKind,
    /// Traversal time of the profile `T` (s).
    pub traversal_time: f64,
    /// Time-optimal traversal time `T*` before smoothing (s).
    pub time_optimal: f64,
    /// Path parameter range `(s0, sf)` (dimensionless).
    pub s_range: (f64, f64),
    /// File length in bytes.
    pub bytes: usize,
}

impl fmt::Display for PlanSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "plan format v{}, {} bytes", self.version, self.bytes)?;
        writeln!(
            f,
            "path: {} joints, {} cubic segments, s in [{}, {}]",
            self.dof, self.segments, self.s_range.0, self.s_range.1
        )?;
        writeln!(f, "profile: {} points ({} intervals)", self.profile_points, self.profile_points - 1)?;
        writeln!(f, "model: {}", self.model.as_str())?;
        write!(f, "traversal time T = {:.6} s, time-optimal T* = {:.6} s", self.traversal_time, self.time_optimal)
    }
}

/// The model block, borrowed from decoded storage. Every array has `n` entries.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PlanModel<'s> {
    /// `K_i u_i = T_i q̈_i + q̇_i` with `u_min ≤ u ≤ u_max` (rad/s).
    JointModels {
        /// Gains `K` (dimensionless, non-zero).
        k: &'s [f64],
        /// Time constants `T` (s, ≥ 0).
        t: &'s [f64],
        /// Lower input limits (rad/s).
        u_min: &'s [f64],
        /// Upper input limits (rad/s).
        u_max: &'s [f64],
    },
    /// `u = q̈` with `qdd_min ≤ q̈ ≤ qdd_max` (rad/s²).
    JointAcceleration {
        /// Lower acceleration limits (rad/s²).
        qdd_min: &'s [f64],
        /// Upper acceleration limits (rad/s²).
        qdd_max: &'s [f64],
    },
}

impl<'s> PlanModel<'s> {
    /// The input limits `(min, max)` the PVC keeps the model's input within.
    pub fn input_limits(&self) -> (&'s [f64], &'s [f64]) {
        match *self {
            Self::JointModels { u_min, u_max, .. } => (u_min, u_max),
            Self::JointAcceleration { qdd_min, qdd_max } => (qdd_min, qdd_max),
        }
    }
}

/// Borrowed views of a decoded plan.
#[derive(Clone, Copy, Debug)]
pub struct PlanView<'s> {
    /// The path `q = f(s)` (rad).
    pub path: CubicSplineRef<'s>,
    /// The profile `v1(s)` (1/s), `v2(s)` (1/s²).
    pub profile: Profile<'s>,
    /// Model and limits.
    pub model: PlanModel<'s>,
    /// The header.
    pub summary: PlanSummary,
}

/// A checked plan: the borrowed bytes and their header. See the module docs.
#[derive(Clone, Copy, Debug)]
pub struct Plan<'a> {
    bytes: &'a [u8],
    summary: PlanSummary,
}

/// Where each array starts in the payload, in values.
struct Layout {
    dof: usize,
    segments: usize,
    points: usize,
    model: ModelKind,
}

impl Layout {
    fn breaks(&self) -> usize {
        0
    }
    fn coeffs(&self) -> usize {
        self.segments + 1
    }
    fn profile(&self) -> usize {
        self.coeffs() + 4 * self.segments * self.dof
    }
    fn model(&self) -> usize {
        self.profile() + 3 * self.points
    }
    fn values(&self) -> usize {
        self.model() + self.model.arrays() * self.dof
    }
}

fn header_field(field: &'static str, value: u64, ok: bool, rule: &'static str) -> Result<(), PlanError> {
    if ok {
        Ok(())
    } else {
        Err(PlanError::Header { field, value, rule })
    }
}

impl<'a> Plan<'a> {
    /// Checks `bytes` completely (see the module docs) without allocating.
    pub fn parse(bytes: &'a [u8]) -> Result<Self, PlanError> {
        if bytes.len() < HEADER_LEN {
            return Err(PlanError::Truncated { len: bytes.len(), need: HEADER_LEN as u64 });
        }
        if bytes[..8] != MAGIC {
            return Err(PlanError::BadMagic);
        }
        let version = read_u16(bytes, offset::VERSION);
        if version != VERSION {
            return Err(PlanError::UnsupportedVersion { found: version });
        }
        let stored = read_u32(bytes, offset::HEADER_CRC);
        let computed = format::crc32(&bytes[..offset::HEADER_CRC]);
        if stored != computed {
            return Err(PlanError::Checksum { part: "header", stored, computed });
        }
        let layout = Self::check_header(bytes)?;
        let need = (HEADER_LEN as u64).saturating_add(8 * layout.values() as u64);
        let declared = read_u64(bytes, offset::PAYLOAD_LEN);
        header_field(
            "payload_len",
            declared,
            declared == 8 * layout.values() as u64,
            "8 × the values the counts imply",
        )?;
        if (bytes.len() as u64) < need {
            return Err(PlanError::Truncated { len: bytes.len(), need });
        }
        if (bytes.len() as u64) > need {
            return Err(PlanError::TrailingBytes { len: bytes.len(), expected: need });
        }
        let payload = &bytes[HEADER_LEN..];
        let stored = read_u32(bytes, offset::PAYLOAD_CRC);
        let computed = format::crc32(payload);
        if stored != computed {
            return Err(PlanError::Checksum { part: "payload", stored, computed });
        }
        let summary = check_values(bytes, &layout)?;
        Ok(Self { bytes, summary })
    }

    /// Header counts against their limits; the layout they imply.
    fn check_header(bytes: &[u8]) -> Result<Layout, PlanError> {
        let header_len = read_u16(bytes, offset::HEADER_LEN);
        header_field("header_len", header_len.into(), usize::from(header_len) == HEADER_LEN, "64")?;
        let flags = read_u32(bytes, offset::FLAGS);
        header_field("flags", flags.into(), flags == 0, "0 in version 1")?;
        let reserved = read_u16(bytes, offset::RESERVED);
        header_field("reserved", reserved.into(), reserved == 0, "0")?;
        let dof = read_u32(bytes, offset::DOF);
        header_field("dof", dof.into(), dof >= 1 && dof as usize <= MAX_DOF, "1..=12 joints")?;
        let segments = read_u32(bytes, offset::SEGMENTS);
        header_field("segments", segments.into(), (1..=format::MAX_SEGMENTS).contains(&segments), "1..=1000000")?;
        let points = read_u32(bytes, offset::PROFILE_POINTS);
        let ok = (2..=format::MAX_PROFILE_POINTS).contains(&points);
        header_field("profile_points", points.into(), ok, "2..=1000000")?;
        let code = read_u16(bytes, offset::MODEL_KIND);
        let model = ModelKind::from_code(code).ok_or(PlanError::Header {
            field: "model_kind",
            value: code.into(),
            rule: "1 (joint models) or 2 (joint acceleration)",
        })?;
        Ok(Layout { dof: dof as usize, segments: segments as usize, points: points as usize, model })
    }

    /// The checked header.
    pub fn summary(&self) -> PlanSummary {
        self.summary
    }

    /// Number of `f64` values [`decode`](Self::decode) needs.
    pub fn storage_len(&self) -> usize {
        self.layout().values()
    }

    fn layout(&self) -> Layout {
        let s = &self.summary;
        Layout { dof: s.dof, segments: s.segments, points: s.profile_points, model: s.model }
    }

    /// Copies the values into `storage` (at least [`storage_len`](Self::storage_len) long;
    /// the rest is left alone) and returns views into it.
    pub fn decode<'s>(&self, storage: &'s mut [f64]) -> Result<PlanView<'s>, PlanError> {
        let l = self.layout();
        let need = l.values();
        if storage.len() < need {
            return Err(PlanError::Storage { need, got: storage.len() });
        }
        for (i, x) in storage[..need].iter_mut().enumerate() {
            *x = read_f64(self.bytes, HEADER_LEN + 8 * i);
        }
        let all: &'s [f64] = &storage[..need];
        let (n, p) = (l.dof, l.points);
        let breaks = &all[l.breaks()..l.coeffs()];
        let coeffs = &all[l.coeffs()..l.profile()];
        let profile = &all[l.profile()..l.model()];
        let model = &all[l.model()..];
        // parse checked every rule these constructors check again
        let path = CubicSplineRef::new(breaks, coeffs, n).map_err(|_| PlanError::Value {
            array: "breaks",
            index: 0,
            value: breaks[0],
            rule: "a valid spline",
        })?;
        let profile = Profile::new(&profile[..p], &profile[p..2 * p], &profile[2 * p..])
            .map_err(|_| PlanError::Value { array: "s", index: 0, value: profile[0], rule: "a valid profile" })?;
        let model = match l.model {
            ModelKind::JointModels => PlanModel::JointModels {
                k: &model[..n],
                t: &model[n..2 * n],
                u_min: &model[2 * n..3 * n],
                u_max: &model[3 * n..],
            },
            ModelKind::JointAcceleration => PlanModel::JointAcceleration { qdd_min: &model[..n], qdd_max: &model[n..] },
        };
        Ok(PlanView { path, profile, model, summary: self.summary })
    }
}

/// Reads array entries from the payload.
struct Arrays<'b> {
    bytes: &'b [u8],
}

impl Arrays<'_> {
    fn at(&self, start: usize, i: usize) -> f64 {
        read_f64(self.bytes, HEADER_LEN + 8 * (start + i))
    }

    /// Checks `rule(x_i, x_{i−1})` for entries `0..len` of the array at `start`.
    fn check(
        &self,
        array: &'static str,
        start: usize,
        len: usize,
        rule: &'static str,
        ok: impl Fn(f64, Option<f64>) -> bool,
    ) -> Result<(), PlanError> {
        let mut prev = None;
        for index in 0..len {
            let value = self.at(start, index);
            if !ok(value, prev) {
                return Err(PlanError::Value { array, index, value, rule });
            }
            prev = Some(value);
        }
        Ok(())
    }
}

fn increasing(x: f64, prev: Option<f64>) -> bool {
    x.is_finite() && !matches!(prev, Some(p) if x <= p)
}

/// Every value rule of docs/plan-format.md; returns the summary.
fn check_values(bytes: &[u8], l: &Layout) -> Result<PlanSummary, PlanError> {
    let a = Arrays { bytes };
    let (n, m, p) = (l.dof, l.segments, l.points);
    let finite = |x: f64, _: Option<f64>| x.is_finite();
    a.check("breaks", l.breaks(), m + 1, "finite and strictly increasing", increasing)?;
    a.check("coeffs", l.coeffs(), 4 * m * n, "finite", finite)?;
    let ps = l.profile();
    a.check("s", ps, p, "finite and strictly increasing", increasing)?;
    a.check("v1", ps + p, p, "finite and >= 0 (1/s)", |x, _| x.is_finite() && x >= 0.0)?;
    a.check("v2", ps + 2 * p, p, "finite (1/s²)", finite)?;
    let s_range = (a.at(ps, 0), a.at(ps, p - 1));
    let (b0, bm) = (a.at(0, 0), a.at(0, m));
    if s_range.0 != b0 {
        return Err(PlanError::Value { array: "s", index: 0, value: s_range.0, rule: "equal to breaks[0]" });
    }
    if s_range.1 != bm {
        return Err(PlanError::Value { array: "s", index: p - 1, value: s_range.1, rule: "equal to the last break" });
    }
    check_model(&a, l)?;
    let times = |at: usize, field: &'static str| {
        let value = read_f64(bytes, at);
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(PlanError::Time { field, value })
        }
    };
    Ok(PlanSummary {
        version: VERSION,
        dof: n,
        segments: m,
        profile_points: p,
        model: l.model,
        traversal_time: times(offset::TRAVERSAL_TIME, "traversal_time")?,
        time_optimal: times(offset::TIME_OPTIMAL, "time_optimal")?,
        s_range,
        bytes: bytes.len(),
    })
}

fn check_model(a: &Arrays<'_>, l: &Layout) -> Result<(), PlanError> {
    let (n, at) = (l.dof, l.model());
    let limits = |lo_name: &'static str, hi_name: &'static str, lo: usize| -> Result<(), PlanError> {
        a.check(lo_name, lo, n, "not NaN, below +inf", |x, _| !x.is_nan() && x < f64::INFINITY)?;
        for j in 0..n {
            let (x, y) = (a.at(lo, j), a.at(lo + n, j));
            if y.is_nan() || y <= x {
                return Err(PlanError::Value {
                    array: hi_name,
                    index: j,
                    value: y,
                    rule: "greater than the lower limit",
                });
            }
        }
        Ok(())
    };
    match l.model {
        ModelKind::JointModels => {
            a.check("K", at, n, "finite and non-zero", |x, _| x.is_finite() && x != 0.0)?;
            a.check("T", at + n, n, "finite and >= 0 s", |x, _| x.is_finite() && x >= 0.0)?;
            limits("u_min", "u_max", at + 2 * n)
        }
        ModelKind::JointAcceleration => limits("qdd_min", "qdd_max", at),
    }
}
