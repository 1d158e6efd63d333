//! Fuzz target `examples_file`: see [`exsets_fuzz_targets::Target::ExamplesFile`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| exsets_fuzz_targets::Target::ExamplesFile.run(data));
