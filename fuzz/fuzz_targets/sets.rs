//! Fuzz target `sets`: see [`exsets_fuzz_targets::Target::Sets`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| exsets_fuzz_targets::Target::Sets.run(data));
