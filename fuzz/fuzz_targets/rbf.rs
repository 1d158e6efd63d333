//! Fuzz target `rbf`: see [`exsets_fuzz_targets::Target::Rbf`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| exsets_fuzz_targets::Target::Rbf.run(data));
