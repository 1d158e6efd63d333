//! Fuzz target `model_file`: see [`exsets_fuzz_targets::Target::ModelFile`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| exsets_fuzz_targets::Target::ModelFile.run(data));
