//! Where a message points: the line and column of a token in a spec's text, and the assertion
//! that a diagnostic with a given message stands there. Shared by the message tests.

#![allow(dead_code)]

use lac_generator::Diagnostics;

/// 1-based line and column of byte `offset` of `text`.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before[before.rfind('\n').map_or(0, |i| i + 1)..]
        .chars()
        .count()
        + 1;
    (line, col)
}

/// The (line, column) of the first `at` at or after the first `from`.
pub fn at(spec: &str, from: &str, at: &str) -> (usize, usize) {
    let start = spec.find(from).expect("`from` is in the spec");
    let offset = start + spec[start..].find(at).expect("`at` follows `from`");
    line_col(spec, offset)
}

/// Asserts a diagnostic at `place` whose message contains `message`.
pub fn assert_message(d: &Diagnostics, place: (usize, usize), message: &str) {
    assert!(
        d.items
            .iter()
            .any(|(l, c, m)| (*l, *c) == place && m.contains(message)),
        "no `{message}` at {place:?}:\n{d}"
    );
}
