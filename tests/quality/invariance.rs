#[allow(unused_imports)]
use super::common::*;
