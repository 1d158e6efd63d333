//! Fuzz target `warp`: see [`exsets_fuzz_targets::Target::Warp`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| exsets_fuzz_targets::Target::Warp.run(data));
