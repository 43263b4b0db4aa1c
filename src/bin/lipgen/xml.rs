//! XML 1.0 escaping for the JUnit documents: text and attribute values that any conforming
//! parser reads back as the original string, as far as XML can carry it.
//!
//! `&`, `<`, `>`, `"` and `'` become entity references everywhere. In attribute values tab,
//! newline and carriage return become character references (a parser would otherwise normalise
//! them to spaces). Characters XML 1.0 cannot carry at all — the C0 controls other than tab,
//! newline and carriage return, and U+FFFE, U+FFFF — not even as references, become U+FFFD.

/// `text` escaped for element content.
pub fn text(text: &str) -> String {
    escape(text, false)
}

/// `value` escaped for an attribute value between double quotes.
pub fn attr(value: &str) -> String {
    escape(value, true)
}

fn escape(s: &str, in_attr: bool) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\t' if in_attr => out.push_str("&#9;"),
            '\n' if in_attr => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            '\t' | '\n' => out.push(c),
            c if !allowed(c) => out.push('\u{FFFD}'),
            c => out.push(c),
        }
    }
    out
}

/// Whether XML 1.0's `Char` production admits `c` (tab, newline and carriage return apart).
fn allowed(c: char) -> bool {
    !matches!(c, '\0'..='\u{1F}' | '\u{FFFE}' | '\u{FFFF}')
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markup_characters_become_entities() {
        assert_eq!(
            text(r#"a < b && c > "d" 'e'"#),
            "a &lt; b &amp;&amp; c &gt; &quot;d&quot; &apos;e&apos;"
        );
        assert_eq!(attr("|∂f/∂θ| ≤ L & <x>"), "|∂f/∂θ| ≤ L &amp; &lt;x&gt;");
    }

    #[test]
    fn whitespace_survives_in_attributes_as_references() {
        assert_eq!(attr("a\tb\nc\rd"), "a&#9;b&#10;c&#13;d");
        assert_eq!(text("a\tb\nc\rd"), "a\tb\nc&#13;d");
    }

    #[test]
    fn characters_xml_cannot_carry_are_replaced() {
        assert_eq!(
            text("a\u{0}b\u{1b}[31mc\u{7}"),
            "a\u{FFFD}b\u{FFFD}[31mc\u{FFFD}"
        );
        assert_eq!(attr("\u{FFFE}\u{FFFF}"), "\u{FFFD}\u{FFFD}");
        // DEL and the C1 controls are legal XML 1.0 characters: kept.
        assert_eq!(text("\u{7f}\u{85}"), "\u{7f}\u{85}");
    }

    #[test]
    fn plain_text_is_unchanged() {
        assert_eq!(text("stribeck.h[0].w: θ̂ = 0.5"), "stribeck.h[0].w: θ̂ = 0.5");
    }
}
