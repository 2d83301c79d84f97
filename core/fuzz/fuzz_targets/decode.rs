//! Feeds arbitrary bytes to both weight decoders: they must return (never panic), anything the
//! `f32` decoder accepts must re-encode to the same bytes, and anything either accepts is
//! sampled through the run-time-shaped model of its joint count.
#![no_main]

use libfuzzer_sys::fuzz_target;

// The raw-bytes target uses only the decode-and-sample half of the shared module.
#[allow(dead_code)]
mod common;

fuzz_target!(|data: &[u8]| {
    common::decode_and_sample(data);
});
