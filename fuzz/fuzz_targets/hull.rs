//! Fuzz target `hull`: see [`exsets_e2e::Target::Hull`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| exsets_e2e::Target::Hull.run(data));
