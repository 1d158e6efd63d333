//! Fuzz target `warp`: see [`exsets_e2e::Target::Warp`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| exsets_e2e::Target::Warp.run(data));
