//! Feeds arbitrary bytes to the weight decoder: it must return (never panic), and anything it
//! accepts must re-encode to the same bytes.
#![no_main]

use armflow_core::{Model, format};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = format::read_header(data);
    // A small periodic shape (2 joints, 8 channels, embedding 4, 2 blocks) and a table shape.
    let mut storage = vec![0.0f32; 4096];
    if let Ok(h) = format::read_header(data) {
        storage.truncate(h.arch.param_count().min(4096));
    }
    if let Ok(m) = format::decode::<_, 2, 4, 8, 4, 2>(data, storage.clone()) {
        let again = format::encode(m.arch(), m.params()).unwrap();
        assert_eq!(again, data);
    }
    let _: Result<Model<Vec<f32>, 2, 4, 8, 0, 2>, _> = format::decode(data, storage);
});
