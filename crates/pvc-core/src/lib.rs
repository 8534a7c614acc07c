//! `pvc-core`: the online half of pvc.
//!
//! Everything here runs inside a robot's control period: it allocates nothing, does no I/O,
//! knows no clock and never panics on finite or non-finite input. Builds as `#![no_std]`
//! without the default `std` feature.
//!
//! Units are SI and radians throughout: path parameter `s` is dimensionless, `ṡ` in 1/s,
//! `s̈` in 1/s², joint positions in rad.
#![cfg_attr(not(feature = "std"), no_std)]

pub mod bounds;
pub mod closed_loop;
pub mod controller;
pub mod controller_computed_torque;
pub mod filter;
pub mod follower;
pub mod integrator;
pub mod irb140;
pub mod kinematics;
pub mod names;
pub mod path;
pub mod plan;
pub mod plant;
pub mod plant_double_integrator;
pub mod plant_friction;
pub mod plant_linear;
pub mod plant_noise;
pub mod plant_rigid_body;
pub mod plant_saturation;
pub mod profile;
pub mod pvc;
pub mod rng;

/// Largest number of joints pvc-core handles (fixed-size state everywhere, no allocation).
/// Lives at the crate root so that the PVC and its `β` filter both read it without importing
/// each other.
pub const MAX_DOF: usize = 12;
