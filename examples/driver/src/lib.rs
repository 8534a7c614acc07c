//! A robot driver that really runs, built on `pvc_core::follower`: the driver side and the
//! robot-controller side as two processes exchanging an EGM-like state / reference pair over
//! UDP on loopback every 4 ms (250 Hz). See `examples/driver/README.md` for the commands.
//!
//! | file | what |
//! |---|---|
//! | `message.rs` | the wire layout (state in, joint position + velocity reference out) |
//! | `transport.rs` | the [`transport::Transport`] trait the loops use, and a seeded packet dropper |
//! | `udp.rs` | the UDP transport (the only file that knows sockets) |
//! | `clock.rs` | a loop that sleeps to absolute deadlines |
//! | `driver.rs` | the driver loop: newest state → follower → reference, checks, log |
//! | `robot.rs` | the simulated robot: the plan's joint models with noise, a servo, state out |
//! | `runlog.rs` | the MCAP log through pvc-log (the only file that uses it) |
//! | `plans.rs` | plans solved by pvc-opt and written by its plan writer |

pub mod clock;
pub mod driver;
pub mod message;
pub mod plans;
pub mod robot;
pub mod runlog;
pub mod transport;
pub mod udp;
