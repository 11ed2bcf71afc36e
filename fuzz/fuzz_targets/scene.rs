//! Any bytes posted to `/v1/scenes` as JSON and as YAML: a scene or a 4xx.
#![no_main]

use graspd::wire::obstacles::SceneSpec;

libfuzzer_sys::fuzz_target!(|bytes: &[u8]| {
    for yaml in [false, true] {
        if let Err(e) = SceneSpec::parse(bytes, yaml) {
            graspd_fuzz::refused_with_a_4xx(e);
        }
    }
});
