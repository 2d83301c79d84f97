//! Arbitrary bytes behind a valid version-1 preamble, the length and CRC-32 rewritten so the
//! fuzzer gets past the checksum into the header, the extensions and the tensors: whatever
//! decodes (any shape the format admits) is sampled, one by one and in a batch.
#![no_main]

use libfuzzer_sys::fuzz_target;

mod common;

fuzz_target!(|data: &[u8]| {
    common::decode_and_sample(&common::resealed(1, data));
});
