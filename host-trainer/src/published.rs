//! The figures the seed write-up (the blog post the method comes from) publishes for its
//! 2-link scene: the one owner of every number armflow quotes from it.

/// Collision-free share of its flow-matching model's samples.
pub const FREE_RATE: f64 = 0.962;
/// Collision-free share of uniform draws on its scene.
pub const UNIFORM_FREE_RATE: f64 = 0.656;
/// Euler steps it integrates, one network evaluation each.
pub const NFE: u32 = 100;
/// Parameters of its MLP (2 -> 512 x 5 -> 2 with a 512-wide time embedding).
pub const PARAMS: usize = 1_578_498;
