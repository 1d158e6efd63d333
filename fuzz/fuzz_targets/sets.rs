//! Fuzz target `sets`: see [`exsets_e2e::Target::Sets`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| exsets_e2e::Target::Sets.run(data));
