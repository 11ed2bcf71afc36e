//! Any bytes posted to `/v1/jobs` as a JSON or a YAML manifest: its items or a 4xx.
#![no_main]

libfuzzer_sys::fuzz_target!(|bytes: &[u8]| {
    for yaml in [false, true] {
        match graspd::service::jobs::expand(bytes, yaml, 1000) {
            Ok(items) => assert!(items.len() <= 1000, "{} items past the limit", items.len()),
            Err(e) => graspd_fuzz::refused_with_a_4xx(e),
        }
    }
});
