//! Any bytes uploaded as a point cloud (the first byte picks PCD, PLY without faces or
//! XYZ): an object reconstructed from them, or a 4xx.
#![no_main]

libfuzzer_sys::fuzz_target!(|bytes: &[u8]| {
    graspd_fuzz::cloud(bytes);
});
