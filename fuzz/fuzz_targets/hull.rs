//! Fuzz target `hull`: see [`exsets_fuzz_targets::Target::Hull`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| exsets_fuzz_targets::Target::Hull.run(data));
