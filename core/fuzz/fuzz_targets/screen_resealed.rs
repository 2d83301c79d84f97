//! Arbitrary bytes behind a valid version-3 (screen) preamble, resealed with a correct length
//! and CRC, then a valid screen file with its bytes after the header rewritten and resealed:
//! the screen decoder must return (never panic), anything it accepts must re-encode to the
//! same bytes (when it skipped no extension), and its score must be finite or a typed error.
#![no_main]

use armflow_core::screen::format;
use libfuzzer_sys::fuzz_target;

#[allow(dead_code)]
mod common;

/// The largest screen the target decodes (a bound on the fuzzer's allocation, not the core's).
const MAX_PARAMS: usize = 1 << 20;

fn decode_and_score<const D: usize>(bytes: &[u8]) {
    let Ok(h) = format::read_header(bytes) else {
        return;
    };
    if h.arch.param_count() > MAX_PARAMS || h.arch.joints as usize != D {
        return;
    }
    let mut storage = vec![0.0f32; h.arch.param_count()];
    let Ok(s) = format::decode::<_, D>(bytes, &mut storage[..]) else {
        return;
    };
    if h.skipped_extensions == 0 {
        let again = format::encode(s.arch(), s.params()).expect("a decoded screen encodes");
        assert_eq!(again, bytes, "a decoded screen re-encodes to its bytes");
    }
    for q in [[0.0f32; D], [3.0f32; D], [-1.5f32; D]] {
        if let Ok(v) = s.score(&q) {
            assert!(v.is_finite());
        }
    }
}

fn any_joints(bytes: &[u8]) {
    decode_and_score::<1>(bytes);
    decode_and_score::<2>(bytes);
    decode_and_score::<3>(bytes);
    decode_and_score::<7>(bytes);
    decode_and_score::<8>(bytes);
}

fuzz_target!(|data: &[u8]| {
    any_joints(&common::resealed(3, data));
    // A valid screen with bytes from the input written over it from an offset the input picks.
    let arch = armflow_core::screen::ScreenArch {
        joints: 2,
        channels: 4,
        blocks: 1,
        features: armflow_core::screen::ScreenFeatures::Chain,
        activation: armflow_core::Activation::Relu,
        threshold: 0.0,
        candidates: 4,
    };
    let base = format::encode(&arch, &vec![0.25; arch.param_count()]).expect("a valid screen");
    let mut bytes = base[..base.len() - 4].to_vec();
    let at = 9 + data.first().copied().unwrap_or(0) as usize % (bytes.len() - 9);
    for (b, &v) in bytes[at..].iter_mut().zip(data.iter().skip(1)) {
        *b = v;
    }
    any_joints(&common::seal(bytes));
});
