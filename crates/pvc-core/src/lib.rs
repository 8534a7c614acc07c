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
pub mod filter;
pub mod integrator;
pub mod irb140;
pub mod kinematics;
pub mod names;
pub mod path;
pub mod plant;
pub mod profile;
pub mod pvc;
pub mod rng;
