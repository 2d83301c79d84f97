//! The image's reach run (cfg `armflow_reach`: built with `ARMFLOW_IMAGE_GOALS`): every built-in
//! goal (pose or position, [`built::POSE_GOALS`] or [`built::POSITION_GOALS`]) served twice
//! through the firmware loop's `Reacher`, from the goal-conditioned model and from uniform
//! starts (the random-restart baseline), each request timed by `SysTick`
//! under `-icount shift=0`. One JSON line per kind of start: the kept solutions' bits (goal row,
//! then the angles), the counts, instructions per valid solution and the worst request.

use crate::{exit, icount};
use armflow_core::Condition;
use armflow_core::Sampler;
use armflow_core::reach::{Goal, Request, request_seed};
use armflow_core::rng::{Prng, SeedableRng};
use armflow_firmware_sim::built::{self, JOINTS, OBSTACLE_CAPACITY};
use armflow_firmware_sim::reach::{ReachFailure, Reacher, Starts};
use armflow_firmware_sim::run::write_hex;
use core::fmt::Write;
use cortex_m_semihosting::hio::HostStream;

/// Solutions kept per goal (the CLI's default).
const KEEP: usize = 8;

/// Serves every built-in goal with model and with uniform starts, prints the two
/// reports and exits (0; 1 when a goal or a request is refused). `overhead_milli` is the cost
/// of an empty pair of readings (1/1000 instruction), taken off every request.
pub fn run_and_exit<V: Condition<JOINTS>>(
    model: &V,
    scene: &armflow_core::SpatialScene<JOINTS, OBSTACLE_CAPACITY>,
    (sampler, goal): (Sampler, Option<armflow_core::reach::GoalEncoding>),
    (overhead_milli, boot_insns): (u64, u64),
    out: &mut HostStream,
) -> ! {
    let reacher = Reacher::new(model, scene, sampler, goal, Request::default());
    for (label, starts) in [("model", Starts::Model), ("baseline", Starts::Uniform)] {
        let (mut draws, mut valid, mut solved, mut iterations) = (0u64, 0u64, 0u64, 0u64);
        let (mut total, mut worst) = (0u64, 0u64);
        let _ = write!(out, "{{\"reach\":\"{label}\",\"kept_hex\":[");
        let mut first = true;
        let poses = built::POSE_GOALS
            .iter()
            .map(|g| Goal::pose([g[0], g[1], g[2]], [g[3], g[4], g[5], g[6]]));
        let points = built::POSITION_GOALS.iter().map(|g| Goal::position(*g));
        for (row, goal) in poses.chain(points).enumerate() {
            let Ok(goal) = goal else {
                let _ = writeln!(out, "]}}\ngoal row {row} refused");
                exit::failure()
            };
            let mut rng = Prng::seed_from_u64(request_seed(built::SEED, row as u64));
            let start = icount::now();
            let served = reacher.serve::<_, KEEP>(&goal, &mut rng, starts);
            let milli = icount::ticks_to_insns(icount::now() - start) * 1000;
            let insns = milli.saturating_sub(overhead_milli) / 1000;
            total += insns;
            worst = worst.max(insns);
            match served {
                Ok(found) => {
                    draws += u64::from(found.draws);
                    valid += u64::from(found.valid_draws);
                    iterations += u64::from(found.iterations);
                    solved += 1;
                    for q in &found.kept {
                        let _ = write!(out, "{}\"{row}:", if first { "" } else { "," });
                        let _ = write_hex(out, q);
                        let _ = out.write_char('"');
                        first = false;
                    }
                }
                Err(ReachFailure::Unsolved {
                    draws: d,
                    iterations: k,
                }) => {
                    draws += u64::from(d);
                    iterations += u64::from(k);
                }
                Err(ReachFailure::Refused(e)) => {
                    let _ = writeln!(out, "]}}\ngoal row {row}: {e}");
                    exit::failure()
                }
            }
        }
        let _ = writeln!(
            out,
            "],\"goals\":{},\"solved\":{solved},\"draws\":{draws},\"valid_draws\":{valid},\"iterations\":{iterations},\"instructions\":{total},\"instructions_per_valid_solution\":{},\"worst_request_instructions\":{worst},\"nfe_per_draw\":{},\"boot_instructions\":{boot_insns}}}",
            built::POSE_GOALS.len() + built::POSITION_GOALS.len(),
            total / valid.max(1),
            if starts == Starts::Model {
                sampler.nfe()
            } else {
                0
            },
        );
    }
    exit::success()
}
