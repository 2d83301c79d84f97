//! Arbitrary bytes behind a valid version-2 (quantised) preamble, resealed like
//! `decode_resealed`, then a valid quantised file (the seed-scene model, or the Panda's
//! goal-conditioned one, by the input's first bit) with its quantisation section and tensors
//! rewritten by the fuzzer and resealed: the quantised decoder checks every byte in place, and
//! whatever it accepts is sampled (a goal model with a conditioning input).
#![no_main]

use libfuzzer_sys::fuzz_target;

mod common;

/// The shipped quantised seed-scene model: a valid file to mutate behind its header.
static SHIPPED: &[u8] = include_bytes!("../../../weights/two-link.int8.postcard");
/// The shipped quantised goal-conditioned Panda model (conditioning beyond the component code).
static POSE: &[u8] = include_bytes!("../../../weights/panda-shelf.pose.int8.postcard");

fuzz_target!(|data: &[u8]| {
    common::decode_and_sample(&common::resealed(2, data));
    // A shipped file from its quantisation section on, bytes overwritten by the input.
    let base = if data.first().is_some_and(|b| b & 1 == 1) { POSE } else { SHIPPED };
    let Ok(h) = armflow_core::format::read_quantized_header(base) else {
        return;
    };
    let mut bytes = base[..base.len() - 4].to_vec();
    let at = h.tensors_at + (data.first().copied().unwrap_or(0) as usize / 2 * 37) % (bytes.len() - h.tensors_at);
    for (b, &v) in bytes[at..].iter_mut().zip(data.iter().skip(1)) {
        *b = v;
    }
    common::decode_and_sample(&common::seal(bytes));
});
