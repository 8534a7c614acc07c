//! The plan file's byte layout (docs/plan-format.md), in one place: the loader here and the
//! writer in `pvc-opt` both read these constants.
//!
//! Everything is little-endian. A fixed 64-byte header, then a payload of `f64` arrays with
//! no padding between them. Offsets below are from the start of the file.

/// The first eight bytes of every plan file.
pub const MAGIC: [u8; 8] = *b"PVCPLAN\0";

/// The format version this build writes and reads.
pub const VERSION: u16 = 1;

/// Length of the header in bytes (the payload starts here).
pub const HEADER_LEN: usize = 64;

/// Largest number of spline segments a plan may hold (a limit checked before any size is
/// computed: 1 000 000 segments of 6 joints are 192 MB of coefficients).
pub const MAX_SEGMENTS: u32 = 1_000_000;

/// Largest number of profile points a plan may hold.
pub const MAX_PROFILE_POINTS: u32 = 1_000_000;

/// Header field offsets (bytes).
pub mod offset {
    /// `[u8; 8]` [`MAGIC`](super::MAGIC).
    pub const MAGIC: usize = 0;
    /// `u16` format version.
    pub const VERSION: usize = 8;
    /// `u16` header length ([`HEADER_LEN`](super::HEADER_LEN)).
    pub const HEADER_LEN: usize = 10;
    /// `u32` flags, 0 in version 1.
    pub const FLAGS: usize = 12;
    /// `u32` number of joints `n`.
    pub const DOF: usize = 16;
    /// `u32` number of spline segments `m`.
    pub const SEGMENTS: usize = 20;
    /// `u32` number of profile points `P`.
    pub const PROFILE_POINTS: usize = 24;
    /// `u16` model kind ([`ModelKind`](super::ModelKind)).
    pub const MODEL_KIND: usize = 28;
    /// `u16` reserved, 0.
    pub const RESERVED: usize = 30;
    /// `f64` traversal time of the profile `T` (s).
    pub const TRAVERSAL_TIME: usize = 32;
    /// `f64` time-optimal traversal time `T*` (s) before smoothing.
    pub const TIME_OPTIMAL: usize = 40;
    /// `u64` payload length in bytes.
    pub const PAYLOAD_LEN: usize = 48;
    /// `u32` CRC-32 of the payload.
    pub const PAYLOAD_CRC: usize = 56;
    /// `u32` CRC-32 of header bytes `0..60`.
    pub const HEADER_CRC: usize = 60;
}

/// What the model block of the payload holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ModelKind {
    /// The thesis's joint models `K_i u_i = T_i q̈_i + q̇_i` (eq. 4.5) with input limits:
    /// four arrays of `n` values, `K` (dimensionless), `T` (s), `u_min`, `u_max` (rad/s).
    /// Code 1.
    JointModels,
    /// A double integrator per joint, `u_i = q̈_i`, with joint acceleration limits: two arrays
    /// of `n` values, `qdd_min`, `qdd_max` (rad/s²). Code 2.
    JointAcceleration,
}

impl ModelKind {
    /// The code written in the header. (Code 3 is reserved for a later rigid-body model.)
    pub const fn code(self) -> u16 {
        match self {
            Self::JointModels => 1,
            Self::JointAcceleration => 2,
        }
    }

    /// The kind for a header code, if this version knows it.
    pub const fn from_code(code: u16) -> Option<Self> {
        match code {
            1 => Some(Self::JointModels),
            2 => Some(Self::JointAcceleration),
            _ => None,
        }
    }

    /// Number of per-joint arrays in the model block.
    pub const fn arrays(self) -> usize {
        match self {
            Self::JointModels => 4,
            Self::JointAcceleration => 2,
        }
    }

    /// A stable snake_case name (`"joint_models"`, `"joint_acceleration"`).
    pub const fn as_str(self) -> &'static str {
        match self {
            Self::JointModels => "joint_models",
            Self::JointAcceleration => "joint_acceleration",
        }
    }
}

/// Number of `f64` values in the payload for these sizes, or `None` on overflow: breaks
/// `m + 1`, coefficients `4 m n`, profile `3 P`, model `arrays · n`.
pub fn payload_values(dof: usize, segments: usize, points: usize, kind: ModelKind) -> Option<usize> {
    let coeffs = segments.checked_mul(dof)?.checked_mul(4)?;
    let profile = points.checked_mul(3)?;
    let model = kind.arrays().checked_mul(dof)?;
    segments.checked_add(1)?.checked_add(coeffs)?.checked_add(profile)?.checked_add(model)
}

/// Reads a little-endian `u16` at `at` (the caller checked the length).
pub fn read_u16(bytes: &[u8], at: usize) -> u16 {
    u16::from_le_bytes([bytes[at], bytes[at + 1]])
}

/// Reads a little-endian `u32` at `at` (the caller checked the length).
pub fn read_u32(bytes: &[u8], at: usize) -> u32 {
    let mut b = [0u8; 4];
    b.copy_from_slice(&bytes[at..at + 4]);
    u32::from_le_bytes(b)
}

/// Reads a little-endian `u64` at `at` (the caller checked the length).
pub fn read_u64(bytes: &[u8], at: usize) -> u64 {
    let mut b = [0u8; 8];
    b.copy_from_slice(&bytes[at..at + 8]);
    u64::from_le_bytes(b)
}

/// Reads a little-endian IEEE-754 `f64` at `at` (the caller checked the length); no alignment
/// needed.
pub fn read_f64(bytes: &[u8], at: usize) -> f64 {
    f64::from_bits(read_u64(bytes, at))
}

/// Slicing-by-8 tables: `CRC_TABLES[0]` is the byte-wise table, `CRC_TABLES[k][i]` the CRC of
/// byte `i` followed by `k` zero bytes (8 KiB, built at compile time).
const CRC_TABLES: [[u32; 256]; 8] = crc_tables();

const fn crc_tables() -> [[u32; 256]; 8] {
    let mut t = [[0u32; 256]; 8];
    let mut i = 0;
    while i < 256 {
        let mut c = i as u32;
        let mut k = 0;
        while k < 8 {
            c = if c & 1 != 0 { 0xEDB8_8320 ^ (c >> 1) } else { c >> 1 };
            k += 1;
        }
        t[0][i] = c;
        i += 1;
    }
    let mut k = 1;
    while k < 8 {
        let mut i = 0;
        while i < 256 {
            let prev = t[k - 1][i];
            t[k][i] = (prev >> 8) ^ t[0][(prev & 0xFF) as usize];
            i += 1;
        }
        k += 1;
    }
    t
}

/// CRC-32/ISO-HDLC (the CRC of zlib, PNG and Python's `zlib.crc32`): reflected polynomial
/// `0xEDB88320`, initial value and final XOR `0xFFFFFFFF`. Eight bytes a step (slicing-by-8).
pub fn crc32(bytes: &[u8]) -> u32 {
    let t = &CRC_TABLES;
    let mut c = 0xFFFF_FFFFu32;
    let mut chunks = bytes.chunks_exact(8);
    for ch in &mut chunks {
        let lo = u32::from_le_bytes([ch[0], ch[1], ch[2], ch[3]]) ^ c;
        let hi = u32::from_le_bytes([ch[4], ch[5], ch[6], ch[7]]);
        let byte = |x: u32, shift: u32| ((x >> shift) & 0xFF) as usize;
        c = t[7][byte(lo, 0)]
            ^ t[6][byte(lo, 8)]
            ^ t[5][byte(lo, 16)]
            ^ t[4][byte(lo, 24)]
            ^ t[3][byte(hi, 0)]
            ^ t[2][byte(hi, 8)]
            ^ t[1][byte(hi, 16)]
            ^ t[0][byte(hi, 24)];
    }
    for &b in chunks.remainder() {
        c = t[0][((c ^ u32::from(b)) & 0xFF) as usize] ^ (c >> 8);
    }
    c ^ 0xFFFF_FFFF
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc32_matches_the_published_check_value() {
        // the catalogue's check value of CRC-32/ISO-HDLC over "123456789"
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
        assert_eq!(crc32(b""), 0);
    }

    #[test]
    fn unaligned_reads_are_little_endian() {
        let mut b = [0u8; 11];
        b[3..11].copy_from_slice(&1.5f64.to_le_bytes());
        assert_eq!(read_f64(&b, 3), 1.5);
        assert_eq!(read_u16(&[0x34, 0x12], 0), 0x1234);
    }
}
