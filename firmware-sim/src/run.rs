//! The firmware's main loop and its report, shared by the host runner and the QEMU image so
//! that both run, count and print exactly the same thing.

use crate::controller::{Controller, Gate, Probe, Stats};
use crate::telemetry::{DigestSink, Frame, Sink, emit};
use armflow_core::decimal::Ratio;
use armflow_core::{Arch, CollisionCheck, VelocityField};
use core::fmt::{self, Write};
use rand_core::Rng;

/// A [`Frame::Stats`] report goes out every this many ticks, and after the last tick.
pub const REPORT_EVERY: u32 = 100;

/// Runs `ticks` ticks of `controller`: each tick's result goes to `sink` as one
/// [`Frame::Handoff`] or [`Frame::TickFailed`], the statistics as a [`Frame::Stats`] every
/// [`REPORT_EVERY`] ticks and after the last one. `probe` sees every model draw, every
/// collision check and every tick (the tick's span covers [`Controller::tick_probed`] only, not
/// the telemetry).
pub fn run<V, C, R, K, P, G, const N: usize>(
    controller: &mut Controller<'_, V, C, R, N, G>,
    ticks: u32,
    sink: &mut K,
    probe: &mut P,
) where
    V: VelocityField<N> + ?Sized,
    C: CollisionCheck<N> + ?Sized,
    R: Rng,
    K: Sink + ?Sized,
    P: Probe<N> + ?Sized,
    G: Gate<N>,
{
    for tick in 0..ticks {
        let start = probe.now();
        let result = controller.tick_probed(probe);
        let end = probe.now();
        probe.ticked(tick, &result, start, end);
        let frame = match &result {
            Ok(h) => Frame::handoff(tick, h),
            Err(e) => Frame::TickFailed {
                tick,
                code: e.code(),
            },
        };
        emit(sink, &frame);
        if (tick + 1) % REPORT_EVERY == 0 || tick + 1 == ticks {
            emit(sink, &Frame::Stats(*controller.stats()));
        }
    }
}

/// The classical baseline the model is measured against: uniform rejection sampling with the
/// same exact check, drawing with the check's own [`uniform`](CollisionCheck::uniform) (as the
/// loop's fallback does) until `valid` draws were free. Returns the number of draws it took
/// and an FNV-1a digest of the free configurations' bits, so both runners can show they drew
/// the same ones.
pub fn rejection<C, R, const N: usize>(check: &C, rng: &mut R, valid: u32) -> (u64, u64)
where
    C: CollisionCheck<N> + ?Sized,
    R: Rng,
{
    let (mut draws, mut found) = (0u64, 0u32);
    let mut digest = 0xcbf2_9ce4_8422_2325u64;
    while found < valid {
        let q = check.uniform(rng);
        draws += 1;
        if check.is_free(&q) {
            found += 1;
            for v in q {
                for b in v.to_bits().to_le_bytes() {
                    digest = (digest ^ b as u64).wrapping_mul(0x0100_0000_01b3);
                }
            }
        }
    }
    (draws, digest)
}

/// The seed of the rejection baseline's generator for a run of seed `seed` (its own stream,
/// so the baseline never shares draws with the loop).
pub const fn rejection_seed(seed: u64) -> u64 {
    seed ^ 0x5eed_0f0b_a5e1_19e0
}

/// The frame announcing a successful boot.
pub fn booted(arch: &Arch, params: usize, nfe: u32, crc: u32) -> Frame {
    Frame::Booted {
        joints: arch.joints as u8,
        params: params as u32,
        nfe,
        crc,
    }
}

/// Writes a configuration's `f32` bits as hex words joined by `:` (`3fc90fdb:bf3504f3`).
pub fn write_hex<W: Write + ?Sized>(w: &mut W, q: &[f32]) -> fmt::Result {
    for (i, a) in q.iter().enumerate() {
        if i > 0 {
            w.write_char(':')?;
        }
        write!(w, "{:08x}", a.to_bits())?;
    }
    Ok(())
}

/// Writes `"key":[ "hex", ... ]` for the given configurations.
pub fn write_hex_list<W: Write + ?Sized, const N: usize>(
    w: &mut W,
    key: &str,
    samples: &[[f32; N]],
) -> fmt::Result {
    write!(w, "\"{key}\":[")?;
    for (i, q) in samples.iter().enumerate() {
        if i > 0 {
            w.write_char(',')?;
        }
        w.write_char('"')?;
        write_hex(w, q)?;
        w.write_char('"')?;
    }
    w.write_char(']')
}

/// Writes the JSON fields (no braces, no trailing comma) both runners report: the statistics,
/// the first samples' bits and the telemetry stream's size and digest.
pub fn write_common_fields<W: Write + ?Sized, const N: usize>(
    w: &mut W,
    stats: &Stats,
    first_samples: &[[f32; N]],
    telemetry: &DigestSink,
) -> fmt::Result {
    write!(
        w,
        "\"ticks\":{},\"samples_drawn\":{},\"first_try_valid\":{},\"first_try_valid_rate\":{},\
         \"valid_rate\":{},\"retries_histogram\":[",
        stats.ticks,
        stats.samples_drawn,
        stats.first_try_valid,
        Ratio(stats.first_try_valid, stats.ticks),
        Ratio(stats.valid, stats.ticks),
    )?;
    for (i, n) in stats.retries_histogram.iter().enumerate() {
        if i > 0 {
            w.write_char(',')?;
        }
        write!(w, "{n}")?;
    }
    write!(
        w,
        "],\"fallbacks\":{},\"exhausted\":{},\"collision_checks\":{},\"max_nfe_per_tick\":{},\
         \"max_checks_per_tick\":{},",
        stats.fallbacks,
        stats.exhausted,
        stats.collision_checks,
        stats.max_nfe_per_tick,
        stats.max_checks_per_tick,
    )?;
    write_hex_list(w, "first_samples_hex", first_samples)?;
    write!(
        w,
        ",\"telemetry_frames\":{},\"telemetry_bytes\":{},\"telemetry_fnv\":\"{:016x}\"",
        telemetry.count.frames, telemetry.count.bytes, telemetry.fnv
    )
}

/// Writes `value`'s `Display` text as a JSON string literal (quotes, backslashes and control
/// characters escaped), without a buffer.
pub fn write_json_str<W: Write + ?Sized>(w: &mut W, value: &dyn fmt::Display) -> fmt::Result {
    struct Escape<'a, W: Write + ?Sized>(&'a mut W);
    impl<W: Write + ?Sized> Write for Escape<'_, W> {
        fn write_str(&mut self, s: &str) -> fmt::Result {
            for c in s.chars() {
                match c {
                    '"' => self.0.write_str("\\\"")?,
                    '\\' => self.0.write_str("\\\\")?,
                    c if (c as u32) < 0x20 => write!(self.0, "\\u{:04x}", c as u32)?,
                    c => self.0.write_char(c)?,
                }
            }
            Ok(())
        }
    }
    w.write_char('"')?;
    write!(Escape(w), "{value}")?;
    w.write_char('"')
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fixed-capacity text buffer.
    struct Buf([u8; 256], usize);

    impl Buf {
        fn text(&self) -> &str {
            core::str::from_utf8(&self.0[..self.1]).unwrap()
        }
    }

    impl Write for Buf {
        fn write_str(&mut self, s: &str) -> fmt::Result {
            let end = self.1 + s.len();
            self.0
                .get_mut(self.1..end)
                .ok_or(fmt::Error)?
                .copy_from_slice(s.as_bytes());
            self.1 = end;
            Ok(())
        }
    }

    #[test]
    fn hex_lists_and_strings() {
        let mut b = Buf([0; 256], 0);
        write_hex_list(&mut b, "k", &[[1.0f32, -2.0], [0.0, 0.5]]).unwrap();
        assert_eq!(b.text(), r#""k":["3f800000:c0000000","00000000:3f000000"]"#);
        let mut b = Buf([0; 256], 0);
        write_json_str(&mut b, &"a \"b\" \\ c\n").unwrap();
        assert_eq!(b.text(), r#""a \"b\" \\ c\u000a""#);
    }
}
