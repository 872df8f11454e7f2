//! The engine adapter over `rapier2d-f64` (double precision): `adapter.rs` with `rapier`
//! bound to this precision's crate.

use rapier2d_f64 as rapier;

// The same source as f32.rs on purpose: one adapter, two precisions.
#[allow(clippy::duplicate_mod)]
#[path = "adapter.rs"]
mod adapter;

pub(super) use adapter::simulate;
