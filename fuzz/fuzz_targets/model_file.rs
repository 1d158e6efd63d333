//! Fuzz target `model_file`: see [`exsets_e2e::Target::ModelFile`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| exsets_e2e::Target::ModelFile.run(data));
