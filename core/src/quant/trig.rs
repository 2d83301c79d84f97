//! The integer sine the quantised model computes its periodic features with.
//!
//! `libm::sinf` works in `f64`, which a Cortex-M4F emulates in software: one call measured
//! 1,279 instructions under QEMU, so the four features of a 2-joint arm would cost 41,000
//! instructions per sample of 8 network evaluations, most of the whole budget. The quantised
//! model rounds its features onto a 16-bit (or 8-bit) grid anyway, so it computes them in
//! integers straight onto that grid: the angle becomes a 32-bit phase (one `f32` multiply and
//! two conversions), a quarter-wave table of 257 points gives `32767 sin` with linear
//! interpolation. Every step is exact integer arithmetic after the phase, so host and target
//! agree bit for bit, and the error is bounded by [`MAX_ERROR`] (tested against `libm::sin`).
//!
//! # Example
//! ```
//! use armflow_core::quant::trig;
//! let (s, c) = trig::sin_cos_q15(core::f32::consts::FRAC_PI_6);
//! assert!((s as f32 / 32767.0 - 0.5).abs() <= trig::MAX_ERROR);
//! assert!((c as f32 / 32767.0 - 0.866_025_4).abs() <= trig::MAX_ERROR);
//! ```

/// `1 / (2 pi)` rounded to `f32`: turns per radian.
const INV_TAU: f32 = 0.159_154_94;

/// Largest distance of [`sin_cos_q15`]'s values (divided by 32,767) from the exact sine and
/// cosine, for angles of magnitude up to 64 radians: 1.5 steps of the 16-bit grid (about
/// `4.6e-5`). Table rounding gives half a step, interpolation 0.16 of one and the final
/// rounding another half; the phase's `f32` rounding adds a little more as angles grow.
pub const MAX_ERROR: f32 = 1.5 / 32767.0;

/// `round(32767 sin(i pi / 512))` for `i` in `0..=256`: a quarter wave.
static QUARTER: [i16; 257] = [
    0, 201, 402, 603, 804, 1005, 1206, 1407, 1608, 1809, 2009, 2210, 2410, 2611, 2811, 3012, 3212,
    3412, 3612, 3811, 4011, 4210, 4410, 4609, 4808, 5007, 5205, 5404, 5602, 5800, 5998, 6195, 6393,
    6590, 6786, 6983, 7179, 7375, 7571, 7767, 7962, 8157, 8351, 8545, 8739, 8933, 9126, 9319, 9512,
    9704, 9896, 10087, 10278, 10469, 10659, 10849, 11039, 11228, 11417, 11605, 11793, 11980, 12167,
    12353, 12539, 12725, 12910, 13094, 13279, 13462, 13645, 13828, 14010, 14191, 14372, 14553,
    14732, 14912, 15090, 15269, 15446, 15623, 15800, 15976, 16151, 16325, 16499, 16673, 16846,
    17018, 17189, 17360, 17530, 17700, 17869, 18037, 18204, 18371, 18537, 18703, 18868, 19032,
    19195, 19357, 19519, 19680, 19841, 20000, 20159, 20317, 20475, 20631, 20787, 20942, 21096,
    21250, 21403, 21554, 21705, 21856, 22005, 22154, 22301, 22448, 22594, 22739, 22884, 23027,
    23170, 23311, 23452, 23592, 23731, 23870, 24007, 24143, 24279, 24413, 24547, 24680, 24811,
    24942, 25072, 25201, 25329, 25456, 25582, 25708, 25832, 25955, 26077, 26198, 26319, 26438,
    26556, 26674, 26790, 26905, 27019, 27133, 27245, 27356, 27466, 27575, 27683, 27790, 27896,
    28001, 28105, 28208, 28310, 28411, 28510, 28609, 28706, 28803, 28898, 28992, 29085, 29177,
    29268, 29358, 29447, 29534, 29621, 29706, 29791, 29874, 29956, 30037, 30117, 30195, 30273,
    30349, 30424, 30498, 30571, 30643, 30714, 30783, 30852, 30919, 30985, 31050, 31113, 31176,
    31237, 31297, 31356, 31414, 31470, 31526, 31580, 31633, 31685, 31736, 31785, 31833, 31880,
    31926, 31971, 32014, 32057, 32098, 32137, 32176, 32213, 32250, 32285, 32318, 32351, 32382,
    32412, 32441, 32469, 32495, 32521, 32545, 32567, 32589, 32609, 32628, 32646, 32663, 32678,
    32692, 32705, 32717, 32728, 32737, 32745, 32752, 32757, 32761, 32765, 32766, 32767,
];

/// The angle `x` (radians) as a phase: turns times `2^32`, modulo `2^32`.
///
/// `x / (2 pi)` is rounded to `f32`; its fractional part is exact, and scaled by `2^31` and
/// doubled it keeps 31 bits. Beyond `|x| = 2^23 * 2 pi` an `f32` holds no fraction of a turn and
/// the phase is meaningless (but still the same on every target).
#[inline(always)]
pub fn phase(x: f32) -> u32 {
    let turns = x * INV_TAU;
    // Truncation toward zero; `turns - whole` is exact (Sterbenz), in (-1, 1).
    let whole = turns as i32;
    let frac = turns - whole as f32;
    ((frac * 2_147_483_648.0) as i32 as u32).wrapping_shl(1)
}

/// `32767 sin` of a phase (turns times `2^32`), from the quarter-wave table with linear
/// interpolation on 16 bits of the position between two points, rounded half up.
#[inline(always)]
pub fn sin_phase_q15(phase: u32) -> i16 {
    const QUARTER_TURN: u32 = 1 << 30;
    let quadrant = phase >> 30;
    let mut pos = phase & (QUARTER_TURN - 1);
    if quadrant & 1 == 1 {
        // sin(pi/2 + a) = sin(pi/2 - a): mirror (pos may become exactly a quarter turn).
        pos = QUARTER_TURN - pos;
    }
    // 256 segments of 2^22; the last point is reached as segment 255 at fraction 2^16.
    let i = ((pos >> 22) as usize).min(255);
    let f = ((pos - ((i as u32) << 22)) >> 6) as i32;
    let a = QUARTER[i] as i32;
    let b = QUARTER[i + 1] as i32;
    let v = a + (((b - a) * f + (1 << 15)) >> 16);
    (if quadrant >= 2 { -v } else { v }) as i16
}

/// `(32767 sin x, 32767 cos x)`, each within [`MAX_ERROR`] (times 32,767) of the exact value.
#[inline]
pub fn sin_cos_q15(x: f32) -> (i16, i16) {
    let p = phase(x);
    (sin_phase_q15(p), sin_phase_q15(p.wrapping_add(1 << 30)))
}

/// A value on the 16-bit grid (`1/32767`) moved onto the 8-bit one (`1/127`), rounded half up
/// (`v * 127 / 32768`, which differs from `/ 32767` by at most 0.004 of an 8-bit step).
pub const fn q15_to_q7(v: i16) -> i16 {
    ((v as i32 * 127 + (1 << 14)) >> 15) as i16
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_is_the_rounded_quarter_wave() {
        for (i, &v) in QUARTER.iter().enumerate() {
            let exact = 32767.0 * libm::sin(i as f64 * core::f64::consts::PI / 512.0);
            assert_eq!(v as f64, libm::round(exact), "entry {i}");
        }
    }

    #[test]
    fn within_max_error_everywhere() {
        let mut worst = 0.0f64;
        let n = 400_000;
        for k in 0..=n {
            let x = -64.0 + 128.0 * k as f32 / n as f32;
            let (s, c) = sin_cos_q15(x);
            let es = (s as f64 / 32767.0 - libm::sin(x as f64)).abs();
            let ec = (c as f64 / 32767.0 - libm::cos(x as f64)).abs();
            worst = worst.max(es).max(ec);
        }
        assert!(worst <= MAX_ERROR as f64, "worst {worst:e}");
        // The exact points of the table's quarter turns.
        assert_eq!(sin_phase_q15(0), 0);
        assert_eq!(sin_phase_q15(1 << 30), 32767);
        assert_eq!(sin_phase_q15(1 << 31), 0);
        assert_eq!(sin_phase_q15(3 << 30), -32767);
    }

    #[test]
    fn eight_bit_grid_rounds() {
        assert_eq!(q15_to_q7(32767), 127);
        assert_eq!(q15_to_q7(-32767), -127);
        assert_eq!(q15_to_q7(0), 0);
        assert_eq!(q15_to_q7(16384), 64);
    }
}
