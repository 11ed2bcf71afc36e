//! Any bytes posted to `/v1/hands` as JSON and as YAML: a hand or a 4xx.
#![no_main]

use graspd::service::{DocFormat, hands};

libfuzzer_sys::fuzz_target!(|bytes: &[u8]| {
    for format in [DocFormat::Json, DocFormat::Yaml] {
        if let Err(e) = hands::parse(bytes, format) {
            graspd_fuzz::refused_with_a_4xx(e);
        }
    }
});
