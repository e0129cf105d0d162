#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| mrrt_fuzz::movingai(data));
