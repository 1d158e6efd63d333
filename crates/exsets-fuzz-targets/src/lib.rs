//! The bodies of exsets' fuzz targets.
//!
//! Each [`Target`] turns arbitrary bytes into calls on the library or on the command line's
//! file formats and checks that nothing panics and that the invariants hold. The instrumented
//! fuzzers under `fuzz/` at the repository root (cargo-fuzz, see `scripts/fuzz.sh`) call
//! [`Target::run`], and so does this package's ordinary, uninstrumented test
//! `tests/fuzz_replay.rs`, which replays the committed regression inputs under
//! `fuzz/regressions/` and a few thousand generated inputs.
//!
//! ```
//! use exsets_fuzz_targets::Target;
//! for target in Target::ALL {
//!     // Any input is fine; here an empty one and a few arbitrary bytes.
//!     target.run(&[]);
//!     target.run(b"\x01\x02\x03 arbitrary bytes");
//! }
//! ```
// Every dependency in Cargo.toml is used (a test build also sees the dev-dependencies,
// which each test target uses only in part, so the check is off there).
#![cfg_attr(not(test), warn(unused_crate_dependencies))]

mod fuzz;

pub use fuzz::Target;
