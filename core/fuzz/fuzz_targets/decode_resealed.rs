//! Like `decode`, but first rewrites the declared length and the CRC-32 so the fuzzer gets past
//! the checksum and exercises the header and tensor parsing behind it.
#![no_main]

use armflow_core::{Model, crc, format};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if data.len() < 9 {
        return;
    }
    let mut bytes = b"ARMF\x01".to_vec();
    bytes.extend_from_slice(&[0; 4]);
    bytes.extend_from_slice(&data[9..]);
    let len = (bytes.len() + 4) as u32;
    bytes[5..9].copy_from_slice(&len.to_le_bytes());
    let c = crc::crc32(&bytes);
    bytes.extend_from_slice(&c.to_le_bytes());
    let storage_len = format::read_header(&bytes)
        .map(|h| h.arch.param_count().min(1 << 16))
        .unwrap_or(0);
    if let Ok(m) = format::decode::<_, 2, 4, 8, 4, 2>(&bytes, vec![0.0f32; storage_len]) {
        assert_eq!(format::encode(m.arch(), m.params()).unwrap(), bytes);
    }
    let _: Result<Model<Vec<f32>, 2, 4, 8, 0, 2>, _> = format::decode(&bytes, vec![0.0; storage_len]);
    let _: Result<Model<Vec<f32>, 3, 6, 4, 0, 1>, _> = format::decode(&bytes, vec![0.0; storage_len]);
});
