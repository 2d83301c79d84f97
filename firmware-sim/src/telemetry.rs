//! Telemetry: postcard frames, COBS-framed (a zero byte ends each), into a byte sink.

use crate::controller::{Handoff, Stats};
use serde::{Deserialize, Serialize};

/// The largest encoded frame, sentinel included.
pub const MAX_FRAME: usize = 128;

/// Where frames go: a UART on a device, a buffer on a host.
pub trait Sink {
    /// Writes every byte of `bytes`.
    fn write(&mut self, bytes: &[u8]);
}

/// A sink that keeps only a count of the bytes and frames written.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CountingSink {
    /// Bytes written.
    pub bytes: u64,
    /// Zero bytes written (one per frame).
    pub frames: u64,
}

impl Sink for CountingSink {
    fn write(&mut self, bytes: &[u8]) {
        self.bytes += bytes.len() as u64;
        self.frames += bytes.iter().filter(|&&b| b == 0).count() as u64;
    }
}

impl<K: Sink + ?Sized> Sink for &mut K {
    fn write(&mut self, bytes: &[u8]) {
        (**self).write(bytes);
    }
}

/// Both sinks get every byte, the first one first.
impl<A: Sink, B: Sink> Sink for (A, B) {
    fn write(&mut self, bytes: &[u8]) {
        self.0.write(bytes);
        self.1.write(bytes);
    }
}

/// A sink that keeps a count and a 64-bit FNV-1a digest of the byte stream, so two runs'
/// telemetry can be compared without storing it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DigestSink {
    /// Bytes and frames written.
    pub count: CountingSink,
    /// FNV-1a of every byte written.
    pub fnv: u64,
}

impl Default for DigestSink {
    fn default() -> Self {
        Self {
            count: CountingSink::default(),
            fnv: 0xcbf2_9ce4_8422_2325,
        }
    }
}

impl Sink for DigestSink {
    fn write(&mut self, bytes: &[u8]) {
        self.count.write(bytes);
        for &b in bytes {
            self.fnv = (self.fnv ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
}

/// A sink that splits the stream into frames and decodes each one as its zero byte arrives,
/// handing the result to a callback: what a receiver on the other end of the UART does.
///
/// A frame longer than [`MAX_FRAME`] is reported as a decode error and skipped.
///
/// # Example
/// ```
/// use armflow_firmware_sim::telemetry::{emit, Frame, FrameDecoder};
/// let mut got = None;
/// let mut rx = FrameDecoder::new(|f| got = f.ok());
/// emit(&mut rx, &Frame::BootFailed { code: 5 });
/// drop(rx);
/// assert_eq!(got, Some(Frame::BootFailed { code: 5 }));
/// ```
pub struct FrameDecoder<F: FnMut(Result<Frame, postcard::Error>)> {
    buf: [u8; MAX_FRAME],
    len: usize,
    overflow: bool,
    on_frame: F,
}

impl<F: FnMut(Result<Frame, postcard::Error>)> FrameDecoder<F> {
    /// A decoder calling `on_frame` once per frame.
    pub const fn new(on_frame: F) -> Self {
        Self {
            buf: [0; MAX_FRAME],
            len: 0,
            overflow: false,
            on_frame,
        }
    }
}

impl<F: FnMut(Result<Frame, postcard::Error>)> Sink for FrameDecoder<F> {
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            if let Some(slot) = self.buf.get_mut(self.len) {
                *slot = b;
                self.len += 1;
            } else {
                self.overflow = true;
            }
            if b == 0 {
                let r = if self.overflow {
                    Err(postcard::Error::DeserializeUnexpectedEnd)
                } else {
                    decode_frame(&mut self.buf[..self.len])
                };
                (self.on_frame)(r);
                self.len = 0;
                self.overflow = false;
            }
        }
    }
}

/// A sink that keeps a copy of the last complete frame (a few bytes of RAM, no decoding on the
/// hot path); [`LastFrame::decode`] decodes it afterwards.
#[derive(Clone, Copy, Debug)]
pub struct LastFrame {
    cur: [u8; MAX_FRAME],
    cur_len: usize,
    last: [u8; MAX_FRAME],
    last_len: usize,
}

impl Default for LastFrame {
    fn default() -> Self {
        Self {
            cur: [0; MAX_FRAME],
            cur_len: 0,
            last: [0; MAX_FRAME],
            last_len: 0,
        }
    }
}

impl LastFrame {
    /// Decodes the last complete frame, if there was one.
    pub fn decode(&self) -> Option<Result<Frame, postcard::Error>> {
        if self.last_len == 0 {
            return None;
        }
        let mut copy = self.last;
        Some(decode_frame(&mut copy[..self.last_len]))
    }
}

impl Sink for LastFrame {
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            if let Some(slot) = self.cur.get_mut(self.cur_len) {
                *slot = b;
            }
            self.cur_len += 1;
            if b == 0 {
                if self.cur_len <= MAX_FRAME {
                    self.last = self.cur;
                    self.last_len = self.cur_len;
                }
                self.cur_len = 0;
            }
        }
    }
}

/// One telemetry report.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Frame {
    /// The weights decoded and fit the arm.
    Booted {
        /// Joints driven.
        joints: u8,
        /// Parameters in the model.
        params: u32,
        /// Network evaluations per model draw.
        nfe: u32,
        /// The weight file's CRC-32.
        crc: u32,
    },
    /// The weights were refused; the firmware stops sampling.
    BootFailed {
        /// [`BootError::code`](crate::boot::BootError::code).
        code: u8,
    },
    /// A tick handed on a configuration.
    Handoff {
        /// Tick number, from 0.
        tick: u32,
        /// Number of meaningful angles in `q`.
        joints: u8,
        /// The configuration, zero-padded to 8 angles.
        q: [f32; 8],
        /// Model draws made.
        tries: u8,
        /// Whether the uniform fallback found it.
        fallback: bool,
    },
    /// A tick handed nothing on.
    TickFailed {
        /// Tick number, from 0.
        tick: u32,
        /// [`TickError::code`](crate::controller::TickError::code).
        code: u8,
    },
    /// The statistics so far.
    Stats(Stats),
}

impl Frame {
    /// The frame for a handed-on configuration.
    pub fn handoff<const N: usize>(tick: u32, h: &Handoff<N>) -> Self {
        let mut q = [0.0; 8];
        for (d, s) in q.iter_mut().zip(h.q) {
            *d = s;
        }
        Self::Handoff {
            tick,
            joints: N as u8,
            q,
            tries: h.tries,
            fallback: h.fallback,
        }
    }
}

/// Encodes `frame` (postcard, then COBS with a trailing zero) and writes it to `sink`; returns
/// the bytes written.
///
/// # Example
/// ```
/// use armflow_firmware_sim::telemetry::{emit, CountingSink, Frame};
/// let mut sink = CountingSink::default();
/// emit(&mut sink, &Frame::BootFailed { code: 5 });
/// assert_eq!(sink.frames, 1);
/// ```
pub fn emit<K: Sink + ?Sized>(sink: &mut K, frame: &Frame) -> usize {
    let mut buf = [0u8; MAX_FRAME];
    match postcard::to_slice_cobs(frame, &mut buf) {
        Ok(bytes) => {
            sink.write(bytes);
            bytes.len()
        }
        // Every frame fits MAX_FRAME (a test checks the largest); nothing is written otherwise.
        Err(_) => 0,
    }
}

/// Decodes one COBS frame in place (the bytes up to and including its zero).
pub fn decode_frame(frame: &mut [u8]) -> Result<Frame, postcard::Error> {
    postcard::from_bytes_cobs(frame)
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Buf([u8; 1024], usize);

    impl Sink for Buf {
        fn write(&mut self, bytes: &[u8]) {
            self.0[self.1..self.1 + bytes.len()].copy_from_slice(bytes);
            self.1 += bytes.len();
        }
    }

    #[test]
    fn sinks_compose() {
        let frames = [
            Frame::BootFailed { code: 5 },
            Frame::TickFailed { tick: 9, code: 80 },
        ];
        let mut got = [None, None];
        let mut n = 0;
        let mut sink = (
            (DigestSink::default(), LastFrame::default()),
            FrameDecoder::new(|f| {
                got[n] = f.ok();
                n += 1;
            }),
        );
        for f in &frames {
            emit(&mut sink, f);
        }
        let ((digest, last), _) = sink;
        assert_eq!(got, [Some(frames[0]), Some(frames[1])]);
        assert_eq!(last.decode(), Some(Ok(frames[1])));
        assert_eq!(digest.count.frames, 2);
        let mut again = DigestSink::default();
        for f in &frames {
            emit(&mut again, f);
        }
        assert_eq!(again, digest);
        assert_ne!(again.fnv, DigestSink::default().fnv);
    }

    #[test]
    fn frames_round_trip_and_fit() {
        let stats = Stats {
            ticks: u32::MAX,
            samples_drawn: u32::MAX,
            first_try_valid: u32::MAX,
            valid: u32::MAX,
            retries_histogram: [u32::MAX; 8],
            fallbacks: u32::MAX,
            exhausted: u32::MAX,
            collision_checks: u64::MAX,
            max_nfe_per_tick: u32::MAX,
            max_checks_per_tick: u32::MAX,
        };
        let frames = [
            Frame::Booted {
                joints: 2,
                params: 9000,
                nfe: 8,
                crc: 0xDEAD_BEEF,
            },
            Frame::BootFailed { code: 5 },
            Frame::Handoff {
                tick: u32::MAX,
                joints: 8,
                q: [f32::MIN; 8],
                tries: 8,
                fallback: true,
            },
            Frame::TickFailed { tick: 3, code: 80 },
            Frame::Stats(stats),
        ];
        let mut sink = Buf([0; 1024], 0);
        for f in &frames {
            assert!(emit(&mut sink, f) > 0, "{f:?} does not fit");
        }
        let mut rest = &mut sink.0[..sink.1];
        for f in &frames {
            let end = rest.iter().position(|&b| b == 0).unwrap() + 1;
            let (one, tail) = rest.split_at_mut(end);
            assert_eq!(&decode_frame(one).unwrap(), f);
            rest = tail;
        }
    }
}
