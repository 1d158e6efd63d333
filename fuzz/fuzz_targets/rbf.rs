//! Fuzz target `rbf`: see [`exsets_e2e::Target::Rbf`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| exsets_e2e::Target::Rbf.run(data));
