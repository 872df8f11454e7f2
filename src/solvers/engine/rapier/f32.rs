//! The engine adapter over `rapier2d` (single precision). Same source as the double-precision
//! one; single precision stops improving below dt = 1e-3 (a test measures the floor).

use rapier2d as rapier;

// The same source as f64.rs on purpose: one adapter, two precisions.
#[allow(clippy::duplicate_mod)]
#[path = "adapter.rs"]
mod adapter;

pub(super) use adapter::simulate;
