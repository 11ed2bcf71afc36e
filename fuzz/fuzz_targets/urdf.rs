//! Any bytes uploaded as the URDF of a bundle: an object or a 4xx.
#![no_main]

libfuzzer_sys::fuzz_target!(|bytes: &[u8]| graspd_fuzz::urdf(bytes));
