//! CRC-32 (ISO-HDLC, the one zlib, PNG and Ethernet use), for the weight file's trailer.
//!
//! Written out here (a 1 KiB table built at compile time) to keep the core's dependencies to the
//! few it is allowed. It is checked against this CRC's standard check value, 0xCBF43926 for the
//! ASCII bytes `123456789`, in [`crc32`]'s example and in `core/tests/format.rs` (which also
//! checks that no bytes give 0).

/// The CRC of every 4-bit value: a byte takes two lookups, and the table 64 bytes of flash
/// rather than the 1 KiB of a byte-wide one (this runs once per boot on a controller).
const fn make_table() -> [u32; 16] {
    let mut table = [0u32; 16];
    let mut i = 0;
    while i < 16 {
        let mut c = i as u32;
        let mut k = 0;
        while k < 4 {
            c = if c & 1 != 0 {
                0xEDB8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
            k += 1;
        }
        table[i] = c;
        i += 1;
    }
    table
}

static TABLE: [u32; 16] = make_table();

/// The CRC-32 of `bytes`.
///
/// # Example
/// ```
/// assert_eq!(armflow_core::crc::crc32(b"123456789"), 0xCBF4_3926);
/// ```
pub fn crc32(bytes: &[u8]) -> u32 {
    let mut c = !0u32;
    for &b in bytes {
        c = TABLE[((c ^ b as u32) & 0xF) as usize] ^ (c >> 4);
        c = TABLE[((c ^ (b >> 4) as u32) & 0xF) as usize] ^ (c >> 4);
    }
    !c
}
