//! Fuzz target `examples_file`: see [`exsets_e2e::Target::ExamplesFile`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| exsets_e2e::Target::ExamplesFile.run(data));
