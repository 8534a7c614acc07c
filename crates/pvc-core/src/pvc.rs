//! The Path Velocity Controller (thesis ch. 3, eq. 3.14; §4.4; listings D.5–D.7).
//!
//! [`Pvc::step`] runs one control period: from the controller's `β1, β2` (`τ = β1 σ̈ + β2`
//! per joint, computed from the current `σ, σ̇` and measurements) and the input limits it
//! computes the bounds on `σ̈` (eq. 3.4–3.5), the command
//! `u = γ² v2(σ) + α/2 (γ² v1(σ)² − σ̇²)` (eq. 3.14), saturates it (D.6), updates the profile
//! scaling `γ` (eq. 3.13, D.7), integrates `σ, σ̇, γ` by `h` and applies the stopper.
//!
//! The PVC owns only its state (`σ, σ̇, γ`, switches, a profile cursor, the `β` filter); the
//! profile is borrowed per step. It allocates nothing, never panics and returns finite values
//! whatever the input: `σ ∈ [s0, sf]` never decreases, `σ̇ ≥ 0`, `γ ∈ [0, 1]`. The output says
//! why it slowed or stopped ([`Reason`]). It does not evaluate the path nor compute `β`: that
//! is the controller's job.
//!
//! Units: `σ` in the unit of the path parameter `s` (written `[s]`, dimensionless for a path
//! on `[0, 1]`), `σ̇` in `[s]`/s, `σ̈` in `[s]`/s², `h` in s.
//!
//! Defaults differ from the thesis where it failed; [`PvcSettings::thesis`] gives the
//! thesis's Simulink scheme back. With the defaults (exact integration, `v1²`-linear
//! interpolation, period-averaged `v2`, terminal landing) a nominal run follows `v1` to
//! rounding and ends at rest exactly at `sf` in the optimiser's time `T*`, to one period.
//!
//! ## What the scheme does to `T/T*` and to the end of the path
//!
//! Open loop, one joint `τ = σ̈` with wide limits, the rest-to-rest profile
//! `v1² = (π/11)² s (1 − s)` on 201 points (`T* = 11.002 s`, the sum
//! `Σ 2Δs/(v1_i + v1_{i+1})`); `sfeps = 1e-6`. From
//! `cargo test -p pvc-core --lib scheme_comparison_table -- --ignored --nocapture`:
//!
//! | settings | h (ms) | T/T* | end |
//! |---|---|---|---|
//! | `thesis(0, 0)` | 4 | 0.9813 | overshoots to sf, σ̇ = 8.5e-3/s in the last period |
//! | `thesis(500, 0)` | 4 | 1.0089 | stalled at σ = 0.999128 (within 1/α of sf) |
//! | default, Euler, α = 500 | 4 | 0.9984 | at sf, σ̇ = 5.9e-4/s in the last period |
//! | default, Linear, α = 500 | 4 | 1.1176 | at sf (slow exponential departure from and approach to rest) |
//! | default (α = 0 or 500) | 4 | 0.9994 | at sf, σ̇ = 4.1e-4/s in the last period |
//! | `thesis(0, 0)` | 0.5 | 0.9931 | overshoots to sf, σ̇ = 3.0e-3/s |
//! | `thesis(500, 0)` | 0.5 | 1.0010 | stalled at σ = 0.999105 |
//! | default (α = 0 or 500) | 0.5 | 0.9994 | at sf, σ̇ = 2.9e-4/s |
//!
//! The default's 0.06 % below `T*` is the stopper: it skips the last `sfeps` of a constant
//! deceleration `a`, `√(2 sfeps/a)` = 7 ms here (`sfeps = 0` lands in `T*` to one period).
//! Linear interpolation of `v1` is what costs the thesis's scheme its ends: `v1 ∝ s − s0`
//! near a rest point makes `σ` leave and approach it exponentially, and the `v2` table
//! disagrees with it there, so eq. 3.14 brakes to rest before `sf` (§4.4, Simulation 5).
//!
//! ## Speed override, pause and fault stop (issue 13; issue 11 §6)
//!
//! A speed scale `κ ∈ [0, 1]` multiplies the profile: the PVC follows `κ γ v1(σ)`. It moves
//! towards the override ([`Pvc::set_speed_override`]) at no more than
//! [`PvcSettings::override_rate`] per second. While `κ` is below 1 or moving (and until the
//! speed is back on the profile), the command is the constant `σ̈` that ends the period at
//! `κ γ v1` ([`Pvc::set_speed_override`]), saturated by the bounds like eq. 3.14's — so the
//! inputs stay within their limits and the path is never left; at `κ = 1` nothing changes
//! from eq. 3.14 (same bits). `κ = 0` brakes to rest and holds there ([`Reason::Paused`]).
//!
//! **Fault stop policy.** The PVC never moves on blindly: an unusable input (NaN, `±∞`,
//! wrong lengths) latches a fault stop. From that period on the target scale is 0, `σ̈ ≤ 0`
//! always (the PVC never accelerates in a fault), and the bounds are those of the last
//! usable input while the input stays unusable ("the limits it still trusts"), the current
//! ones once it is usable again. So `σ̇` never grows and `σ` advances by at most `h σ̇` a
//! period (property-tested). At rest it reports [`Reason::FaultStop`] (and counts as still,
//! so a simulation ends as stalled). Only [`Pvc::clear_fault`] resumes; a driver may also
//! latch it ([`Pvc::fault_stop`], e.g. for stale measurements, see `follower`).
//!
//! ```
//! use pvc_core::profile::Profile;
//! use pvc_core::pvc::{Pvc, PvcSettings};
//!
//! // rest to rest: accelerate at 1/s² to s = 0.5, then decelerate (v1² piecewise linear)
//! let (s, v1, v2) = ([0.0, 0.5, 1.0], [0.0, 1.0, 0.0], [1.0, 0.0, -1.0]);
//! let profile = Profile::new(&s, &v1, &v2).expect("valid tables");
//! let mut pvc = Pvc::for_profile(PvcSettings::default(), &profile).expect("valid settings");
//! let mut periods = 0;
//! while !pvc.finished() {
//!     // a controller gives β1, β2 from pvc.sigma(), pvc.sigma_dot() and measurements; here
//!     // one joint with τ = σ̈ (β1 = 1, β2 = 0) and |τ| ≤ 10
//!     let out = pvc.step(&profile, &[1.0], &[0.0], &[-10.0], &[10.0]);
//!     // ... the controller applies τ = β1 · out.sigma_ddot + β2 for this period
//!     periods += 1;
//! }
//! assert_eq!(pvc.sigma(), 1.0);
//! // T* = 2 s; the period in which σ reaches sf contains it
//! assert!((periods as f64 * 0.004 - 2.0).abs() <= 0.004);
//! ```

use crate::bounds::{acceleration_bounds, AccelBounds};
use crate::filter::BetaFilter;
pub use crate::integrator::Integrator;
use crate::integrator::{advance, advance_gamma};
use crate::profile::Profile;
use core::fmt;

/// Largest number of joints the PVC handles (re-exported from the crate root).
pub use crate::MAX_DOF;

/// Largest `σ̇` the PVC ever holds (`[s]`/s); keeps `σ̇²` finite under hostile inputs.
pub const SIGMA_DOT_LIMIT: f64 = 1e100;

/// What the PVC does when the bounds are inverted, `σ̈min > σ̈max` (thesis §4.7): no `σ̈`
/// keeps every joint within its limits.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum BoundsPolicy {
    /// The thesis (listing D.6): `σ̈ = u` unsaturated, `limits_active = false`. Reproduces the
    /// thesis, including its failure: when the profile is too fast for the real robot the
    /// path keeps accelerating at `v2` and the inputs stay beyond their limits.
    PassThrough,
    /// `σ̈ = min(u, σ̈max)`: never accelerate more than the most restrictive upper bound
    /// allows, `limits_active = true` (so `γ` may scale the profile down, D.7). Inverted bounds
    /// almost always come from a path speed the robot cannot hold (`β2` beyond a limit, e.g.
    /// through `ṡ²` terms); slowing down shrinks `β2` and the bounds un-invert. The unit test
    /// `decelerate_recovers_feasibility_where_pass_through_does_not` shows it on a joint with
    /// `β2 ∝ σ̇²`. The price: when the inversion comes from a joint whose `β1` is tiny but
    /// above [`PvcSettings::beta1_tolerance`] (thesis §4.7: noise, a joint reversing), its
    /// upper bound is huge and negative and the path brakes to rest within a period or a few
    /// (`hardest_joint_ignores_a_joint_that_sigma_ddot_barely_moves`); raise the tolerance or
    /// filter `β` against that. The default.
    #[default]
    Decelerate,
    /// Of the two joints that set the conflicting bounds, honour the one whose input reacts
    /// most to `σ̈` relative to its range, `|β1_i| / (τmax_i − τmin_i)` (ties: the upper
    /// bound): `σ̈` is that joint's bound, `limits_active = true`.
    HardestJoint,
}

/// How the PVC reads `v1(σ), v2(σ)` between the profile's grid points.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Interpolation {
    /// `v1` and `v2` both linear in `s`, as Simulink's lookup tables (thesis §4.4) and
    /// [`Profile::lookup`]. The two are then not consistent (`v2 ≠ v1 dv1/ds` between grid
    /// points), which near a rest-to-rest end makes `σ̇` fall to 0 before `sf` (thesis §4.6,
    /// Simulation 5).
    Linear,
    /// `b = v1²` linear in `s` and `v2 = (b_{i+1} − b_i)/(2 Δs_i)` constant on each interval:
    /// the optimiser's own model (`b_{k+1} − b_k = 2 a_k Δs_k`). `v2` is then exactly
    /// `d(v1²/2)/ds`, the traversal time of `v1` is the optimiser's `T`, and with
    /// [`Integrator::ExactConstantAcceleration`] a rest-to-rest profile ends exactly at `sf`.
    /// The profile's `v2` table is not read; outside the table `v2 = 0`. The default.
    #[default]
    SquaredSpeed,
}

/// Settings of the PVC. Units in each field's doc; see [`Default`] for the defaults.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PvcSettings {
    /// Sample time (s), `0 < h ≤ 1`. Default 0.004 (the IRB140's control period).
    pub h: f64,
    /// Internal feedback gain `α` of eq. 3.14 (per unit of `s`: the speed error
    /// `γ² v1² − σ̇²` decays as `exp(−α (σ − σ0))` along the path), `≥ 0`. Default 0
    /// (the thesis's Simulation 1; it used 500 on a path with `s ∈ [0, 1]`).
    pub alpha: f64,
    /// Profile-scaling gain `k` of eq. 3.10 (per unit of `s`), `≥ 0`; 0 disables scaling.
    /// Default 0 (the thesis used 50, with the rule `1/k <` the first acceleration interval).
    pub k: f64,
    /// Stopper tolerance `sfeps` (unit of `s`), `0 ≤ sfeps < sf − s0`: within it of `sf`,
    /// `σ` is set to `sf` and the PVC stops. Default 1e-6.
    pub sfeps: f64,
    /// Tolerance on `|β1|` of listing D.5 (unit of `β1`, input unit · s²), `≥ 0`: joints with
    /// `|β1| ≤` it do not bound `σ̈`. Default 1e-9.
    pub beta1_tolerance: f64,
    /// What to do with inverted bounds. Default [`BoundsPolicy::Decelerate`].
    pub bounds_policy: BoundsPolicy,
    /// Integration scheme. Default [`Integrator::ExactConstantAcceleration`].
    pub integrator: Integrator,
    /// Profile interpolation. Default [`Interpolation::SquaredSpeed`].
    pub interpolation: Interpolation,
    /// Time constant (s, > 0) of a first-order low-pass filter on `β1, β2` (thesis §4.7, ch. 5),
    /// or `None` for no filter. Default `None`.
    pub beta_filter_time_constant: Option<f64>,
    /// Consecutive still periods (see [`stall_speed`](Self::stall_speed)) after which the PVC
    /// reports [`Reason::Stalled`], `≥ 1`. Default 25 (0.1 s at 4 ms).
    pub stall_steps: u32,
    /// A period short of `sf − sfeps` is still when `σ̈ ≤ 0` and afterwards `σ` has not moved
    /// or `σ̇ ≤ stall_speed` (`[s]`/s, finite, `≥ 0`). The speed test catches the slow death
    /// of eq. 3.14 where the profile says `v1 = 0` over a stretch: there `u = −α σ̇²/2` and
    /// `σ̇` decays only as `2/(α t)`, so `σ` creeps on forever. Default 1e-6 (11.6 days for a
    /// path of length 1).
    pub stall_speed: f64,
    /// Largest `|σ̈|` (unit of `s`/s²) the PVC ever applies or reports, `> 0`; replaces the
    /// thesis's `±1e6` for infinite bounds. Default 1e6.
    pub accel_limit: f64,
    /// End-of-path landing: in the profile's last interval, when the profile ends at rest
    /// (`v1 = 0` at its last point) and `σ̇ > 0`, eq. 3.14's `u` is bounded by the constant
    /// deceleration that comes to rest exactly at `sf`, `l = −σ̇² / (2 (sf − σ))`: `min(u, l)`
    /// when faster than the scaled profile `γ v1` (but `l` where `u` would come to rest inside
    /// the period), `max(u, l)` otherwise (then still saturated by the bounds). On the nominal trajectory `u = l`. It removes the two ways
    /// the thesis's PVC ends badly: stopping short of `sf` (eq. 3.14 has equilibria at rest
    /// within `1/α` of `sf`; §4.4 "implementation issues", Simulation 5) and overshooting `sf`
    /// with speed left. Default true; false in [`PvcSettings::thesis`].
    pub terminal_landing: bool,
    /// Largest rate of change of the speed scale `κ` (1/s, finite, `> 0`): how fast a new
    /// speed override ([`Pvc::set_speed_override`]), a pause (override 0) or a fault stop
    /// ([`Pvc::fault_stop`]) takes effect. Default 2 (from full speed to rest in 0.5 s unless
    /// the bounds brake harder or allow less).
    pub override_rate: f64,
}

impl Default for PvcSettings {
    fn default() -> Self {
        Self {
            h: 0.004,
            alpha: 0.0,
            k: 0.0,
            sfeps: 1e-6,
            beta1_tolerance: 1e-9,
            bounds_policy: BoundsPolicy::default(),
            integrator: Integrator::default(),
            interpolation: Interpolation::default(),
            beta_filter_time_constant: None,
            stall_steps: 25,
            stall_speed: 1e-6,
            accel_limit: 1e6,
            terminal_landing: true,
            override_rate: 2.0,
        }
    }
}

impl PvcSettings {
    /// The thesis's Simulink PVC (§4.4, D.5–D.7) with gains `alpha`, `k`: forward Euler,
    /// linear lookup tables, inverted bounds passed through, no filter, no landing; `h`
    /// 0.004 s. Use it to reproduce the thesis's simulations.
    pub fn thesis(alpha: f64, k: f64) -> Self {
        Self {
            alpha,
            k,
            bounds_policy: BoundsPolicy::PassThrough,
            integrator: Integrator::ForwardEuler,
            interpolation: Interpolation::Linear,
            terminal_landing: false,
            ..Self::default()
        }
    }
}

/// Why settings or a path range were rejected.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PvcError {
    /// A setting out of its range: which one, its value, and what was expected.
    InvalidSetting {
        /// Field name in [`PvcSettings`].
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// The admissible range, in words.
        expected: &'static str,
    },
    /// The path range `(s0, sf)` is not finite with `s0 < sf`.
    InvalidRange {
        /// Start of the range.
        s0: f64,
        /// End of the range.
        sf: f64,
    },
}

impl fmt::Display for PvcError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::InvalidSetting { name, value, expected } => {
                write!(f, "PVC setting `{name}` = {value}: expected {expected}")
            }
            Self::InvalidRange { s0, sf } => write!(f, "PVC path range [{s0}, {sf}]: expected finite s0 < sf"),
        }
    }
}

#[cfg(feature = "std")]
impl std::error::Error for PvcError {}

fn check(name: &'static str, value: f64, ok: bool, expected: &'static str) -> Result<(), PvcError> {
    if ok {
        Ok(())
    } else {
        Err(PvcError::InvalidSetting { name, value, expected })
    }
}

impl PvcSettings {
    /// Checks every field against the range in its doc.
    pub fn validate(&self) -> Result<(), PvcError> {
        let finite_nonneg = |x: f64| x.is_finite() && x >= 0.0;
        check("h", self.h, self.h > 0.0 && self.h <= 1.0, "0 < h <= 1 s")?;
        check("alpha", self.alpha, finite_nonneg(self.alpha), "finite alpha >= 0")?;
        check("k", self.k, finite_nonneg(self.k), "finite k >= 0")?;
        check("sfeps", self.sfeps, finite_nonneg(self.sfeps), "finite sfeps >= 0")?;
        check("beta1_tolerance", self.beta1_tolerance, finite_nonneg(self.beta1_tolerance), "finite tolerance >= 0")?;
        if let Some(t) = self.beta_filter_time_constant {
            check("beta_filter_time_constant", t, t.is_finite() && t > 0.0, "finite time constant > 0 s")?;
        }
        check("stall_steps", f64::from(self.stall_steps), self.stall_steps >= 1, "at least 1 step")?;
        check("stall_speed", self.stall_speed, finite_nonneg(self.stall_speed), "finite speed >= 0")?;
        let rate = self.override_rate;
        check("override_rate", rate, rate.is_finite() && rate > 0.0, "finite rate > 0 1/s")?;
        check(
            "accel_limit",
            self.accel_limit,
            self.accel_limit.is_finite() && self.accel_limit > 0.0,
            "finite limit > 0",
        )
    }
}

/// Why the PVC's `σ̈` is what it is in one period (one reason, the first that applies in this
/// order: Off, Stopped, InvalidInput, FaultStop, Paused, Stalled, BoundsInverted, Stopping
/// (stopper), Scaling, SaturatedLow/High, Stopping (landing), Nominal).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Reason {
    /// `σ̈ = u` within the bounds: following the (scaled) profile.
    Nominal,
    /// `u < σ̈min`: held at the lower bound (accelerating more than asked to keep a joint
    /// within its limits).
    SaturatedLow,
    /// `u > σ̈max`: held at the upper bound (slowed by a joint's limit).
    SaturatedHigh,
    /// `σ̈min > σ̈max`: handled by the [`BoundsPolicy`].
    BoundsInverted,
    /// Saturated and `γ` decreased this period (D.7): the profile is being scaled down.
    Scaling,
    /// Coming to rest at `sf`: the stopper set `σ = sf` this period (`σ` reached `sf − sfeps`),
    /// or the terminal landing ([`PvcSettings::terminal_landing`]) is steering the last
    /// interval.
    Stopping,
    /// At `sf`, stopped: `σ̇ = σ̈ = 0`.
    Stopped,
    /// Switched off ([`Pvc::set_enabled`]): every integrator held, `σ̇ = σ̈ = 0`.
    Off,
    /// [`PvcSettings::stall_steps`] still periods in a row short of `sf − sfeps`: not
    /// accelerating and no progress or `σ̇ ≤ stall_speed` (e.g. `σ̇ = 0` with `v2 < 0` near a
    /// rest-to-rest end, thesis §4.4). The state stays at rest, never integrated into a
    /// divergence. Clears by itself when the command accelerates again.
    Stalled,
    /// `β1`, `β2` or the limits unusable this period (length mismatch, more than [`MAX_DOF`]
    /// joints, NaN, `±∞`): the last usable bounds are held (before any, `σ̈ ≤ 0`) and the PVC
    /// latches a fault stop ([`Reason::FaultStop`]).
    InvalidInput,
    /// Fault stop (latched by an invalid input or by [`Pvc::fault_stop`], cleared only by
    /// [`Pvc::clear_fault`]): the speed scale `κ` ramps to 0 at
    /// [`PvcSettings::override_rate`], `σ̈ ≤ 0` (never accelerating) within the bounds of the
    /// last usable input, until the path is at rest on the path. Never moves on blindly.
    FaultStop,
    /// At rest with the speed override at 0 ([`Pvc::set_speed_override`]): a pause.
    Paused,
}

impl Reason {
    /// A stable snake_case name for logs (`"nominal"`, `"saturated_low"`, …).
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Nominal => "nominal",
            Self::SaturatedLow => "saturated_low",
            Self::SaturatedHigh => "saturated_high",
            Self::BoundsInverted => "bounds_inverted",
            Self::Scaling => "scaling",
            Self::Stopping => "stopping",
            Self::Stopped => "stopped",
            Self::Off => "off",
            Self::Stalled => "stalled",
            Self::InvalidInput => "invalid_input",
            Self::FaultStop => "fault_stop",
            Self::Paused => "paused",
        }
    }
}

impl fmt::Display for Reason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// What one [`Pvc::step`] returns: the state the step was computed at, the acceleration for
/// the period and why.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PvcOutput {
    /// `σ` at the start of the period (unit of `s`).
    pub sigma: f64,
    /// `σ̇` at the start of the period (`[s]`/s, ≥ 0).
    pub sigma_dot: f64,
    /// `σ̈` applied over the period (`[s]`/s²): the saturated command, or `−σ̇/h` when the
    /// path comes to rest inside the period. Feed it to the controller.
    pub sigma_ddot: f64,
    /// `γ` at the start of the period, in `[0, 1]`.
    pub gamma: f64,
    /// The unsaturated command `u` of eq. 3.14 (clamped to `±accel_limit`).
    pub u: f64,
    /// `σ̈min` (clamped to `±accel_limit`; 0 when off or stopped).
    pub lower: f64,
    /// `σ̈max` (clamped to `±accel_limit`; 0 when off or stopped).
    pub upper: f64,
    /// Listing D.6's LimitsActive (for the safe policies also true when bounds are inverted).
    pub limits_active: bool,
    /// The joint (from 0) whose bound set `σ̈`, if one did.
    pub limiting_joint: Option<usize>,
    /// Nominal speed `v1(σ)` read from the profile (`[s]`/s).
    pub v1: f64,
    /// Nominal acceleration `v2(σ)` read from the profile (`[s]`/s²); with SquaredSpeed and
    /// exact integration the `γ²`-scaled average over the period that `u` used.
    pub v2: f64,
    /// Why.
    pub reason: Reason,
}

/// Bounds used in a step, after the filter and the hold of unusable inputs.
#[derive(Clone, Copy, Debug)]
struct StepBounds {
    bounds: AccelBounds,
    /// For [`BoundsPolicy::HardestJoint`]: the upper bound's joint is at least as hard.
    upper_is_harder: bool,
    invalid: bool,
}

/// What a step computed before integrating.
#[derive(Clone, Copy, Debug)]
struct Computed {
    v1: f64,
    v2: f64,
    u: f64,
    sdd: f64,
    limits_active: bool,
    side: Side,
    /// In the landing region ([`PvcSettings::terminal_landing`]).
    landing: bool,
    /// The landing deceleration is applied unsaturated with exact integration.
    lands: bool,
    /// The speed scale `κ` at the start of the period.
    scale: f64,
}

/// Which side saturated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Side {
    None,
    Low,
    High,
}

/// The Path Velocity Controller's state. Create with [`Pvc::new`], call [`Pvc::step`] once per
/// control period.
#[derive(Clone, Debug)]
pub struct Pvc {
    settings: PvcSettings,
    s0: f64,
    sf: f64,
    sigma: f64,
    sigma_dot: f64,
    gamma: f64,
    enabled: bool,
    finished: bool,
    segment: usize,
    still_steps: u32,
    held: (f64, f64),
    filter: Option<BetaFilter>,
    /// Speed scale `κ` now, in `[0, 1]`.
    scale: f64,
    /// The override `κ` ramps to, in `[0, 1]`.
    scale_target: f64,
    /// A latched fault stop.
    fault: bool,
    /// Tracking the scaled profile (see [`Pvc::set_speed_override`]): since `κ` left 1, until
    /// a period at `κ = 1` applied the tracking command unsaturated (back on the profile).
    tracking: bool,
}

/// Bounds used before any usable input arrived: do not accelerate.
const INITIAL_HELD: (f64, f64) = (f64::NEG_INFINITY, 0.0);

impl Pvc {
    /// A PVC at rest at `s0` with `γ = 1`, enabled, for the path range `s_range = (s0, sf)`.
    pub fn new(settings: PvcSettings, s_range: (f64, f64)) -> Result<Self, PvcError> {
        settings.validate()?;
        let (s0, sf) = s_range;
        if !(s0.is_finite() && sf.is_finite() && s0 < sf) {
            return Err(PvcError::InvalidRange { s0, sf });
        }
        check("sfeps", settings.sfeps, settings.sfeps < sf - s0, "sfeps < sf - s0")?;
        let filter = settings.beta_filter_time_constant.map(|t| BetaFilter::new(t, settings.h));
        let mut pvc = Self {
            settings,
            s0,
            sf,
            sigma: s0,
            sigma_dot: 0.0,
            gamma: 1.0,
            enabled: true,
            finished: false,
            segment: 0,
            still_steps: 0,
            held: INITIAL_HELD,
            filter,
            scale: 1.0,
            scale_target: 1.0,
            fault: false,
            tracking: false,
        };
        pvc.reset();
        Ok(pvc)
    }

    /// [`Pvc::new`] over the profile's own range.
    pub fn for_profile(settings: PvcSettings, profile: &Profile<'_>) -> Result<Self, PvcError> {
        Self::new(settings, profile.s_range())
    }

    /// The settings.
    pub fn settings(&self) -> &PvcSettings {
        &self.settings
    }

    /// The path range `(s0, sf)`.
    pub fn s_range(&self) -> (f64, f64) {
        (self.s0, self.sf)
    }

    /// Path parameter `σ` (unit of `s`).
    pub fn sigma(&self) -> f64 {
        self.sigma
    }

    /// Path speed `σ̇` (`[s]`/s, ≥ 0).
    pub fn sigma_dot(&self) -> f64 {
        self.sigma_dot
    }

    /// Profile scaling `γ`, in `[0, 1]`: D.7 only ever lowers it, towards `σ̇/v1 ≥ 0`.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }

    /// Whether the PVC is switched on.
    pub fn enabled(&self) -> bool {
        self.enabled
    }

    /// The thesis's `f_switch`: off holds every integrator at rest (`σ`, `γ` kept, `σ̇ = 0`
    /// from the next step, which is an immediate stop of the reference if switched off while
    /// moving); on resumes from there.
    pub fn set_enabled(&mut self, on: bool) {
        self.enabled = on;
    }

    /// Back to rest at `s0`, `γ = 1`, not finished, filter and held bounds forgotten. Keeps
    /// the on/off switch.
    pub fn reset(&mut self) {
        self.sigma = self.s0;
        self.sigma_dot = 0.0;
        self.gamma = 1.0;
        self.finished = false;
        self.segment = 0;
        self.still_steps = 0;
        self.held = INITIAL_HELD;
        self.scale = 1.0;
        self.scale_target = 1.0;
        self.fault = false;
        self.tracking = false;
        if let Some(f) = self.filter.as_mut() {
            f.reset();
        }
    }

    /// Sets the speed override `κ ∈ [0, 1]` (NaN reads as 0, values outside are clamped): the
    /// PVC follows the profile scaled to `κ γ v1(σ)`, reaching a new `κ` at
    /// [`PvcSettings::override_rate`]. While `κ` is below 1 or changing, and afterwards until
    /// `σ̇` is back on `γ v1` (a period whose tracking command was not saturated), `σ̇` tracks
    /// `κ γ v1` at the end of each period within the bounds; otherwise the PVC is eq. 3.14
    /// exactly. `κ = 0` brakes to rest on the path and holds there ([`Reason::Paused`]).
    pub fn set_speed_override(&mut self, kappa: f64) {
        self.scale_target = if kappa.is_nan() { 0.0 } else { kappa.clamp(0.0, 1.0) };
    }

    /// The speed override `κ` the scale ramps to.
    pub fn speed_override(&self) -> f64 {
        self.scale_target
    }

    /// The speed scale `κ` in effect now, in `[0, 1]` (0 once a fault stop has ramped down).
    pub fn speed_scale(&self) -> f64 {
        self.scale
    }

    /// Sets the speed scale in effect now, without a ramp (clamped to `[0, 1]`, NaN → 0): for
    /// taking over a path already moving at `σ̇ = κ v1(σ)`, e.g. with `κ = σ̇ / v1(σ)`; the
    /// scale then ramps from there to the override.
    pub fn set_speed_scale(&mut self, kappa: f64) {
        self.scale = if kappa.is_nan() { 0.0 } else { kappa.clamp(0.0, 1.0) };
    }

    /// Latches a fault stop ([`Reason::FaultStop`]), e.g. when measurements are stale.
    pub fn fault_stop(&mut self) {
        self.fault = true;
    }

    /// Clears a latched fault stop: the scale ramps back to the override from where it is.
    /// The next invalid input latches it again.
    pub fn clear_fault(&mut self) {
        self.fault = false;
    }

    /// Whether a fault stop is latched.
    pub fn faulted(&self) -> bool {
        self.fault
    }

    /// Puts the PVC at `σ, σ̇, γ` (e.g. to resume on a robot, or in tests), not finished.
    /// Values are made safe rather than rejected: `σ` clamped to `[s0, sf]` (NaN → `s0`),
    /// `σ̇` to `[0, SIGMA_DOT_LIMIT]` (NaN → 0), `γ` to `[0, 1]` (NaN → 1).
    pub fn set_state(&mut self, sigma: f64, sigma_dot: f64, gamma: f64) {
        self.sigma = if sigma.is_nan() { self.s0 } else { sigma.clamp(self.s0, self.sf) };
        self.sigma_dot = if sigma_dot.is_nan() { 0.0 } else { sigma_dot.clamp(0.0, SIGMA_DOT_LIMIT) };
        self.gamma = if gamma.is_nan() { 1.0 } else { gamma.clamp(0.0, 1.0) };
        self.finished = false;
        self.still_steps = 0;
    }

    /// Whether the stopper has set `σ = sf` (the path is done).
    pub fn finished(&self) -> bool {
        self.finished
    }

    /// Whether the last step reported [`Reason::Stalled`] conditions (no progress for
    /// `stall_steps` periods short of `sf`).
    pub fn stalled(&self) -> bool {
        self.still_steps >= self.settings.stall_steps
    }

    /// One control period.
    ///
    /// `beta1`, `beta2` (`τ = β1 σ̈ + β2` per joint) are computed by the controller from the
    /// current `σ, σ̇` ([`sigma`](Self::sigma), [`sigma_dot`](Self::sigma_dot)) and
    /// measurements; `tau_min`, `tau_max` are the input limits (`±∞` allowed on the open side).
    /// Returns `σ̈` for this period with the state it was computed at, and advances `σ, σ̇, γ`
    /// by `h`. Never panics; every output is finite.
    pub fn step(
        &mut self,
        profile: &Profile<'_>,
        beta1: &[f64],
        beta2: &[f64],
        tau_min: &[f64],
        tau_max: &[f64],
    ) -> PvcOutput {
        if !self.enabled {
            self.sigma_dot = 0.0;
            return self.rest_output(profile, Reason::Off);
        }
        if self.finished {
            return self.rest_output(profile, Reason::Stopped);
        }
        let (v1, v2, b_sigma) = self.profile_at(profile, self.sigma);
        let b = self.step_bounds(beta1, beta2, tau_min, tau_max);
        self.fault |= b.invalid;
        let (scale, next_scale) = self.ramp_scale();
        if scale == 0.0 && next_scale == 0.0 && self.sigma_dot == 0.0 {
            return self.hold_output(profile, &b);
        }
        let landing = self.landing_applies(profile);
        let exact = self.settings.integrator == Integrator::ExactConstantAcceleration;
        let ramping = scale != 1.0 || next_scale != 1.0;
        let scaled = self.tracking || ramping;
        let (u, v2) = if scaled {
            (self.command_tracking(profile, next_scale, v2), v2)
        } else if exact && self.settings.interpolation == Interpolation::SquaredSpeed {
            let g2v2 = self.period_v2(profile, b_sigma, v2);
            (self.command_scaled(b_sigma, g2v2), g2v2)
        } else {
            (self.command(v1, v2), v2)
        };
        let (u, on_landing) = match landing {
            // scaled (override, pause, fault): the landing may only brake harder, never less
            true if scaled => match self.land(u, scale * v1) {
                (l, true) if l < u => (l, true),
                _ => (u, false),
            },
            true => self.land(u, v1),
            false => (u, false),
        };
        let (mut sdd, limits_active, side) = self.saturate(u, &b);
        if self.fault {
            sdd = sdd.min(0.0); // a fault stop never accelerates
        }
        // back on the profile at κ = 1 once the tracking command went through unsaturated
        self.tracking = scaled && (ramping || side != Side::None || self.fault);
        // applied unsaturated, the landing's exact stop inside a period is at sf
        let lands = on_landing && side == Side::None && exact && !b.bounds.inverted();
        self.finish_step(Computed { v1, v2, u, sdd, limits_active, side, landing, lands, scale }, &b)
    }

    /// `(κ now, κ at the end of the period)`, the latter moved towards the override (0 in a
    /// fault stop) by at most `override_rate · h`; stores the latter.
    fn ramp_scale(&mut self) -> (f64, f64) {
        let now = self.scale;
        let target = if self.fault { 0.0 } else { self.scale_target };
        let step = self.settings.override_rate * self.settings.h;
        let next = if target > now { (now + step).min(target) } else { (now - step).max(target) };
        self.scale = next;
        (now, next)
    }

    /// At rest with `κ = 0` (paused, or a fault stop completed): nothing integrated. A fault
    /// at rest counts as still, so a simulation ends as for a stall.
    fn hold_output(&mut self, profile: &Profile<'_>, b: &StepBounds) -> PvcOutput {
        let reason = if b.invalid {
            Reason::InvalidInput
        } else if self.fault {
            Reason::FaultStop
        } else {
            Reason::Paused
        };
        self.still_steps = if self.fault { self.still_steps.saturating_add(1) } else { 0 };
        self.rest_output(profile, reason)
    }

    /// The constant `σ̈` that ends the period at the scaled profile's speed,
    /// `σ̇ + h σ̈ = κ' γ v1(σ + Δ)`, `Δ = h σ̇ + h² σ̈ / 2`, by fixed-point iteration (`κ'` the
    /// scale at the end of the period). On the scaled profile it is its acceleration; off it,
    /// it closes the speed error in one period (the bounds then limit it). The iteration
    /// starts from that one-period speed correction, except at rest on a rest point of the
    /// profile (`σ̇ = 0`, `v1 = 0`), where it starts from the scaled profile's acceleration
    /// `κ'² γ² v2`: the fixed point that leaves the rest point (`σ̈ = 0` is the other).
    fn command_tracking(&self, profile: &Profile<'_>, next_scale: f64, v2: f64) -> f64 {
        let (h, sd, g) = (self.settings.h, self.sigma_dot, self.gamma);
        let w = |x: f64| next_scale * g * self.speed_at(profile, x);
        let mut target = w(self.sigma);
        let mut u = if sd == 0.0 && target == 0.0 { next_scale * next_scale * g * g * v2 } else { (target - sd) / h };
        for _ in 0..4 {
            let d = h * sd + 0.5 * h * h * u;
            target = w(self.sigma + d.max(0.0));
            let next = (target - sd) / h;
            if !next.is_finite() || next == u {
                break;
            }
            u = next;
        }
        if target == 0.0 && sd > 0.0 {
            // to rest in this period for certain: σ̇ + h u rounds to ≤ 0, never a tiny creep
            -(sd / h) * (1.0 + 1e-9)
        } else if u.is_finite() {
            u
        } else {
            -self.settings.accel_limit
        }
    }

    /// `v1(x)` per [`Interpolation`] (clamped to the table), without moving the cursor.
    fn speed_at(&self, profile: &Profile<'_>, x: f64) -> f64 {
        let (s, v1, _) = profile.tables();
        let x = x.clamp(s[0], s[s.len() - 1]);
        let i = segment_from(s, self.segment, x);
        match self.settings.interpolation {
            Interpolation::Linear => v1[i] + (x - s[i]) / (s[i + 1] - s[i]) * (v1[i + 1] - v1[i]),
            Interpolation::SquaredSpeed => libm::sqrt(squared_speed(s, v1, i, x)),
        }
    }

    /// Whether the terminal landing bounds eq. 3.14 this period (see
    /// [`PvcSettings::terminal_landing`]); call after [`Self::profile_at`] at the current `σ`.
    fn landing_applies(&self, profile: &Profile<'_>) -> bool {
        let (s, v1, _) = profile.tables();
        self.settings.terminal_landing
            && self.sigma_dot > 0.0
            && self.segment == s.len() - 2
            && v1[s.len() - 1] == 0.0
            && self.sigma < self.sf
    }

    /// The landing's command from eq. 3.14's `u`, with `l = −σ̇² / (2 (sf − σ))` the constant
    /// deceleration that comes to rest exactly at `sf`: above the scaled profile `min(u, l)`
    /// (brake at least enough not to overshoot `sf`), but `l` if `u` would come to rest
    /// inside this period; at or below it `max(u, l)` (brake no more than needed to reach
    /// `sf`, recover towards the profile when eq. 3.14 asks to). So the path never comes to
    /// rest short of `sf` unless the bounds force it. Returns the command and whether it is `l`.
    fn land(&self, u: f64, v1: f64) -> (f64, bool) {
        let sd = self.sigma_dot;
        let l = -(sd * sd) / (2.0 * (self.sf - self.sigma));
        let out = if sd <= self.gamma * v1 {
            u.max(l)
        } else if u < l && sd + self.settings.h * u > 0.0 {
            u
        } else {
            l
        };
        (out, out == l)
    }

    /// Integrates, applies the stopper and the stall check, and builds the output.
    fn finish_step(&mut self, c: Computed, b: &StepBounds) -> PvcOutput {
        let Computed { v1, v2, u, sdd, limits_active, side, landing, lands, scale } = c;
        let s = &self.settings;
        let (sigma0, sd0, gamma0) = (self.sigma, self.sigma_dot, self.gamma);
        // γ (eq. 3.13 with D.7's logic) against the scaled profile κ v1, from the state at the
        // start of the period
        let v1_scaled = scale * v1;
        if s.k > 0.0 && limits_active && v1_scaled != 0.0 && gamma0 * v1_scaled >= sd0 && sd0 > 0.0 {
            self.gamma = advance_gamma(s.integrator, s.h, s.k, gamma0, sd0, v1_scaled);
        }
        let adv = advance(s.integrator, s.h, sigma0, sd0, sdd);
        // stopper: σ never decreases, never passes sf, snaps to sf within sfeps
        let mut sigma = if adv.sigma > sigma0 { adv.sigma.min(self.sf) } else { sigma0 };
        // the landing's stop inside the period is at sf by construction (up to rounding)
        let landed = lands && adv.sigma_dot == 0.0;
        let stopping = landed || sigma >= self.sf - s.sfeps;
        if stopping {
            sigma = self.sf;
            self.finished = true;
        }
        let sd = if adv.sigma_dot >= 0.0 { adv.sigma_dot.min(SIGMA_DOT_LIMIT) } else { 0.0 };
        // (−0 from a stop at rest reads as 0)
        let sdd_applied = if adv.sigma_ddot.is_finite() && adv.sigma_ddot != 0.0 {
            adv.sigma_ddot.clamp(-s.accel_limit, s.accel_limit)
        } else {
            0.0
        };
        let still = sdd_applied <= 0.0 && (sigma == sigma0 || sd <= s.stall_speed);
        self.still_steps = if still && !stopping { self.still_steps.saturating_add(1) } else { 0 };
        self.sigma = sigma;
        self.sigma_dot = if stopping { 0.0 } else { sd };
        let reason = self.reason(b, stopping, self.gamma < gamma0, side, landing);
        let lim = s.accel_limit;
        let limiting_joint = match side {
            Side::Low => b.bounds.lower_joint,
            Side::High => b.bounds.upper_joint,
            Side::None => None,
        };
        PvcOutput {
            sigma: sigma0,
            sigma_dot: sd0,
            sigma_ddot: sdd_applied,
            gamma: gamma0,
            u: u.clamp(-lim, lim),
            lower: b.bounds.lower.clamp(-lim, lim),
            upper: b.bounds.upper.clamp(-lim, lim),
            limits_active,
            limiting_joint,
            v1: finite_or_zero(v1).min(SIGMA_DOT_LIMIT),
            v2: finite_or_zero(v2).clamp(-lim, lim),
            reason,
        }
    }

    fn reason(&self, b: &StepBounds, stopping: bool, scaled: bool, side: Side, landing: bool) -> Reason {
        if b.invalid {
            Reason::InvalidInput
        } else if self.fault {
            Reason::FaultStop
        } else if self.stalled() {
            Reason::Stalled
        } else if b.bounds.inverted() {
            Reason::BoundsInverted
        } else if stopping {
            Reason::Stopping
        } else if scaled {
            Reason::Scaling
        } else {
            match side {
                Side::Low => Reason::SaturatedLow,
                Side::High => Reason::SaturatedHigh,
                Side::None if landing => Reason::Stopping,
                Side::None => Reason::Nominal,
            }
        }
    }

    /// Output of a period in which nothing is integrated (off, or stopped at `sf`).
    fn rest_output(&mut self, profile: &Profile<'_>, reason: Reason) -> PvcOutput {
        let (v1, v2, _) = self.profile_at(profile, self.sigma);
        let lim = self.settings.accel_limit;
        PvcOutput {
            sigma: self.sigma,
            sigma_dot: 0.0,
            sigma_ddot: 0.0,
            gamma: self.gamma,
            u: 0.0,
            lower: 0.0,
            upper: 0.0,
            limits_active: false,
            limiting_joint: None,
            v1: finite_or_zero(v1).min(SIGMA_DOT_LIMIT),
            v2: finite_or_zero(v2).clamp(-lim, lim),
            reason,
        }
    }

    /// `u = γ² v2 + α/2 (γ² v1² − σ̇²)` (eq. 3.14), evaluated in exactly this order (the
    /// forward-Euler test unrolls it); NaN (only from overflowing profile values) decelerates.
    fn command(&self, v1: f64, v2: f64) -> f64 {
        let (g, sd, alpha) = (self.gamma, self.sigma_dot, self.settings.alpha);
        let u = g * g * v2 + 0.5 * alpha * (g * g * v1 * v1 - sd * sd);
        if u.is_nan() {
            -self.settings.accel_limit
        } else {
            u
        }
    }

    /// `u = γ² v2 + α/2 (γ² b − σ̇²)` from an already scaled `γ² v2` and `b = v1²`.
    fn command_scaled(&self, b: f64, g2v2: f64) -> f64 {
        let (g, sd, alpha) = (self.gamma, self.sigma_dot, self.settings.alpha);
        let u = g2v2 + 0.5 * alpha * (g * g * b - sd * sd);
        if u.is_nan() {
            -self.settings.accel_limit
        } else {
            u
        }
    }

    /// Saturation of listing D.6 with the [`BoundsPolicy`] for inverted bounds, then clamped to
    /// `±accel_limit`. Returns `(σ̈, limits_active, side)`.
    fn saturate(&self, u: f64, b: &StepBounds) -> (f64, bool, Side) {
        let (lo, hi) = (b.bounds.lower, b.bounds.upper);
        let (sdd, active, side) = if lo <= hi {
            if u < lo {
                (lo, true, Side::Low)
            } else if u > hi {
                (hi, true, Side::High)
            } else {
                (u, false, Side::None)
            }
        } else {
            match self.settings.bounds_policy {
                BoundsPolicy::PassThrough => (u, false, Side::None),
                BoundsPolicy::Decelerate if u > hi => (hi, true, Side::High),
                BoundsPolicy::Decelerate => (u, true, Side::None),
                BoundsPolicy::HardestJoint if b.upper_is_harder => (hi, true, Side::High),
                BoundsPolicy::HardestJoint => (lo, true, Side::Low),
            }
        };
        let lim = self.settings.accel_limit;
        (sdd.clamp(-lim, lim), active, side)
    }

    /// Bounds of this period: filtered `β` if configured, unusable inputs replaced by the last
    /// usable bounds.
    fn step_bounds(&mut self, beta1: &[f64], beta2: &[f64], tau_min: &[f64], tau_max: &[f64]) -> StepBounds {
        let tol = self.settings.beta1_tolerance;
        // checks lengths and finiteness too
        let raw = acceleration_bounds(beta1, beta2, tau_min, tau_max, tol);
        if beta1.len() > MAX_DOF || raw.issue.is_some() {
            let bounds = AccelBounds { lower: self.held.0, upper: self.held.1, ..AccelBounds::UNBOUNDED };
            return StepBounds { bounds, upper_is_harder: true, invalid: true };
        }
        let (bounds, b1) = match self.filter.as_mut() {
            Some(f) => {
                let (b1, b2) = f.update(beta1, beta2);
                (acceleration_bounds(b1, b2, tau_min, tau_max, tol), b1)
            }
            None => (raw, beta1),
        };
        // only HardestJoint reads it, only for inverted bounds: skip the two divisions otherwise
        let upper_is_harder = if self.settings.bounds_policy == BoundsPolicy::HardestJoint && bounds.inverted() {
            let hardness = |j: Option<usize>| j.map_or(0.0, |i| libm::fabs(b1[i]) / (tau_max[i] - tau_min[i]));
            hardness(bounds.upper_joint) >= hardness(bounds.lower_joint)
        } else {
            true
        };
        self.held = (bounds.lower, bounds.upper);
        StepBounds { bounds, upper_is_harder, invalid: false }
    }

    /// `(v1(σ), v2(σ), b(σ) = v1²)` per [`Interpolation`], moving the cursor from the last
    /// segment (`b` is exact for `SquaredSpeed`, `v1²` for `Linear`).
    fn profile_at(&mut self, profile: &Profile<'_>, sigma: f64) -> (f64, f64, f64) {
        let (s, v1, v2) = profile.tables();
        let last = s.len() - 2;
        let (s_lo, s_hi) = (s[0], s[last + 1]);
        let outside = !(sigma >= s_lo && sigma <= s_hi);
        let x = if sigma.is_nan() { s_lo } else { sigma.clamp(s_lo, s_hi) };
        let i = segment_from(s, self.segment, x);
        self.segment = i;
        let ds = s[i + 1] - s[i];
        let t = (x - s[i]) / ds;
        match self.settings.interpolation {
            Interpolation::Linear => {
                let speed = v1[i] + t * (v1[i + 1] - v1[i]);
                (speed, v2[i] + t * (v2[i + 1] - v2[i]), speed * speed)
            }
            Interpolation::SquaredSpeed => {
                let (b0, b1) = (v1[i] * v1[i], v1[i + 1] * v1[i + 1]);
                let b = squared_speed(s, v1, i, x);
                let speed = if b > 0.0 { libm::sqrt(b) } else { 0.0 };
                (speed, if outside { 0.0 } else { (b1 - b0) / (2.0 * ds) }, b)
            }
        }
    }

    /// The `γ²`-scaled profile acceleration averaged over the coming period (SquaredSpeed +
    /// exact integration only): the constant `σ̈` with `σ̇_{k+1}² − σ̇_k² = γ² (b(σ_{k+1}) −
    /// b(σ_k))`, i.e. `σ̈ = γ² (b(σ + Δ) − b(σ)) / (2Δ)` with `Δ = h σ̇ + h² σ̈ / 2`, solved by
    /// fixed-point iteration from the current interval's `γ² v2`. Inside one interval it is
    /// `γ² v2` exactly; across a grid point it keeps the speed error `γ² v1² − σ̇²` unchanged
    /// instead of adding the jump of `v2` times a part of the period.
    fn period_v2(&self, profile: &Profile<'_>, b_sigma: f64, v2: f64) -> f64 {
        let (s, v1, _) = profile.tables();
        let (h, g2, sd) = (self.settings.h, self.gamma * self.gamma, self.sigma_dot);
        let last_s = s[s.len() - 1];
        let seg_end = s[self.segment + 1];
        let mut a = g2 * v2;
        for _ in 0..4 {
            let d = h * sd + 0.5 * h * h * a;
            let x = self.sigma + d;
            if d.is_nan() || d <= 0.0 || (x < seg_end && self.sigma >= s[self.segment]) {
                break; // at rest or decelerating to rest, or staying in the interval
            }
            let x = x.min(last_s);
            let b_end = squared_speed(s, v1, segment_from(s, self.segment, x), x);
            let next = g2 * (b_end - b_sigma) / (2.0 * d);
            if !next.is_finite() || next == a {
                break;
            }
            a = next;
        }
        a
    }
}

/// Index `i` of the interval `[s_i, s_{i+1})` containing `x` (the last one for `x = s_N`),
/// searched from `hint`: amortised O(1) for monotone `x`.
#[inline]
fn segment_from(s: &[f64], hint: usize, x: f64) -> usize {
    let last = s.len() - 2;
    let mut i = hint.min(last);
    while i < last && x >= s[i + 1] {
        i += 1;
    }
    while i > 0 && x < s[i] {
        i -= 1;
    }
    i
}

/// `b = v1²` linear on interval `i` at `x` (clamped ≥ 0).
#[inline]
fn squared_speed(s: &[f64], v1: &[f64], i: usize, x: f64) -> f64 {
    let (b0, b1) = (v1[i] * v1[i], v1[i + 1] * v1[i + 1]);
    let t = (x - s[i]) / (s[i + 1] - s[i]);
    let b = b0 + t * (b1 - b0);
    if b > 0.0 {
        b
    } else {
        0.0
    }
}

fn finite_or_zero(x: f64) -> f64 {
    if x.is_finite() {
        x
    } else {
        0.0
    }
}

#[cfg(all(test, feature = "std"))]
#[path = "pvc_tests.rs"]
mod tests;
