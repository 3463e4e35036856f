//! TOML diagnostics: serde's and the TOML parser's messages in the user's terms (the key an
//! error points into, "did you mean" for unknown keys and values, what would be valid).

use std::ops::Range;

/// The candidate nearest to `word`, if it is near enough to be a plausible typo.
pub fn nearest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let lw = word.to_ascii_lowercase();
    candidates
        .into_iter()
        .map(|c| (strsim::levenshtein(&lw, &c.to_ascii_lowercase()), c))
        .filter(|(d, c)| *d <= (c.chars().count().max(3) / 2).max(2))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

/// "one of `a`, `b`, `c`" with a suggestion when `word` is close to one of them.
pub fn one_of(word: &str, valid: &[&str]) -> String {
    let list = valid
        .iter()
        .map(|v| format!("\"{v}\""))
        .collect::<Vec<_>>()
        .join(", ");
    match nearest(word, valid.iter().copied()) {
        Some(s) => format!("did you mean \"{s}\"? valid values: {list}"),
        None => format!("valid values: {list}"),
    }
}

/// Find the key an error span points into (best effort: the key of the value or the unknown key
/// at the span, else the key on that line).
pub(crate) fn key_of_toml_error(text: &str, span: Option<Range<usize>>) -> String {
    let Some(span) = span else {
        return String::new();
    };
    let start = span.start.min(text.len());
    let mut s = start;
    while s > 0 && !text.is_char_boundary(s) {
        s -= 1;
    }
    let line_start = text[..s].rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[s..].find('\n').map_or(text.len(), |i| s + i);
    let is_key = |c: &char| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.');
    // a value (also inside an inline table, `run_up = { from_hz = "46" }`): the key before it
    if let Some(b) = text[line_start..s].trim_end().strip_suffix('=') {
        let b = b.trim_end();
        let n = b.chars().rev().take_while(is_key).count();
        if n > 0 {
            return b[b.len() - n..].to_string();
        }
    }
    // an unknown key: the span starts at the key itself
    let here: String = text[s..line_end].chars().take_while(is_key).collect();
    if !here.is_empty() && text[s + here.len()..line_end].trim_start().starts_with('=') {
        return here;
    }
    let line = &text[line_start..line_end];
    match line.split_once('=') {
        Some((k, _)) if !k.trim_start().starts_with('[') => k.trim().to_string(),
        _ => line
            .trim()
            .trim_matches(|c| c == '[' || c == ']')
            .to_string(),
    }
}

/// A TOML error in the user's terms: the parser's message, improved by
/// [`improve_toml_message`], with the key it names; a syntax error at the end of the text is
/// an incomplete file.
pub(crate) fn toml_error_message(text: &str, span: Option<Range<usize>>, message: &str) -> String {
    let key = key_of_toml_error(text, span.clone());
    let at_end = span.is_some_and(|s| s.start >= text.trim_end().len());
    let m = message.trim_end();
    if at_end && !m.starts_with("missing field") && !m.starts_with("unknown field") {
        return improve_toml_message("");
    }
    if m == "duplicate key" && !key.is_empty() {
        return format!("duplicate key `{key}`");
    }
    improve_toml_message(message)
}

/// Add a "did you mean" to serde's unknown-field messages and explain untagged enums.
fn improve_toml_message(message: &str) -> String {
    if let Some(rest) = message.strip_prefix("unknown field `") {
        if let Some((field, tail)) = rest.split_once('`') {
            let valid: Vec<&str> = tail.split('`').skip(1).step_by(2).collect();
            let list = valid
                .iter()
                .map(|v| format!("`{v}`"))
                .collect::<Vec<_>>()
                .join(", ");
            return match nearest(field, valid.iter().copied()) {
                Some(s) => {
                    format!("unknown key `{field}`: did you mean `{s}`? valid keys here: {list}")
                }
                None if valid.is_empty() => {
                    format!("unknown key `{field}`: no keys are valid here")
                }
                None => format!("unknown key `{field}`; valid keys here: {list}"),
            };
        }
    }
    if message.contains("RawAxis") {
        return "expected an axis name (\"x\", \"y\" or \"z\") or a vector [x, y, z]".into();
    }
    if message.contains("RawInertia") {
        return "expected principal moments [Jx, Jy, Jz] or a full 3×3 matrix [[..], [..], [..]] (kg·m²)".into();
    }
    // serde's type names mean nothing to a user: say what would be valid in TOML terms
    let mut m = message.trim_end().to_string();
    if m.is_empty() {
        // the TOML parser gives no message when the input ends inside a statement
        return "incomplete TOML here (the file may be cut short): expected `key = value`, with a value after `=`, or a [table] header".into();
    }
    for (rust, toml) in [
        ("expected f64", "expected a number"),
        ("expected i64", "expected a whole number (integer)"),
        ("expected a sequence", "expected an array [..]"),
    ] {
        m = m.replace(rust, toml);
    }
    m
}
#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggestions_pick_the_nearest_key() {
        assert_eq!(
            nearest("stifness", ["name", "stiffness", "damping"]),
            Some("stiffness")
        );
        assert_eq!(nearest("zzzzzz", ["name", "stiffness"]), None);
        assert_eq!(strsim::levenshtein("kitten", "sitting"), 3);
    }
}
