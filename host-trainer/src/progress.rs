//! Progress bars for long loops, on stderr only (indicatif hides them when it is no terminal).

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// A bar of `len` steps labelled `what`, with rate and ETA, drawn on stderr.
pub fn bar(len: u64, what: &str) -> ProgressBar {
    let pb = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr());
    let style =
        ProgressStyle::with_template("{msg:>12} [{bar:30}] {pos}/{len} ({per_sec}, ETA {eta})")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> ");
    pb.set_style(style);
    pb.set_message(what.to_string());
    pb
}

/// A spinner labelled `what` for a step of unknown length, with the elapsed time, on stderr.
pub fn spinner(what: String) -> ProgressBar {
    let pb = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr());
    let style = ProgressStyle::with_template("{spinner} {msg} ({elapsed})")
        .unwrap_or_else(|_| ProgressStyle::default_spinner());
    pb.set_style(style);
    pb.set_message(what);
    pb.enable_steady_tick(std::time::Duration::from_millis(200));
    pb
}

/// How many items between two bar updates for a loop of `len` items (keeps the bar cheap).
pub const fn tick_every(len: usize) -> usize {
    let t = len / 200;
    if t == 0 { 1 } else { t }
}
