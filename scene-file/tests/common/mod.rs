//! Helpers the scene-file tests share.

/// Asserts that `err` refuses each text of `cases` with the message beside it (the text is
/// shown when it does not).
pub fn assert_refusals(err: impl Fn(&str) -> String, cases: &[(&str, &str)]) {
    for &(text, want) in cases {
        assert_eq!(err(text), want, "{text}");
    }
}
