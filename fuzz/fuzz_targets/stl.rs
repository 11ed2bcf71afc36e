//! Any bytes uploaded as a .stl file: an object or a 4xx.
#![no_main]

libfuzzer_sys::fuzz_target!(|bytes: &[u8]| {
    graspd_fuzz::mesh(bytes, graspd::object::MeshFormat::Stl);
});
