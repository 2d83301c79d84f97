//! Tests of `armflow_trainer::seeds`.

use armflow_trainer::seeds::{Stream, derive};

#[test]
fn streams_differ() {
    let s = [
        Stream::Uniform,
        Stream::Reference,
        Stream::Floor,
        Stream::Plot,
        Stream::Data,
        Stream::Train,
        Stream::Components,
        Stream::Choice,
        Stream::Margin,
        Stream::Goals,
        Stream::Calibration,
        Stream::ScreenData,
        Stream::ScreenCheck,
        Stream::Reflow,
    ];
    for (i, a) in s.iter().enumerate() {
        assert_ne!(derive(7, *a), 7);
        for b in &s[i + 1..] {
            assert_ne!(derive(7, *a), derive(7, *b));
        }
    }
    assert_eq!(derive(7, Stream::Floor), derive(7, Stream::Floor));
}
