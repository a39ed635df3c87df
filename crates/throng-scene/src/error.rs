//! [`SceneError`]: what is wrong with a scene file, and where.

use std::fmt;
use std::path::PathBuf;

/// Why a scene could not be loaded, validated or turned into a world.
///
/// Every error names the file; where the problem can be pinned down it also gives the line
/// and column (1-based, columns counted in characters) and the field path in the file's
/// own terms, such as `agents[3].radius` or `groups[1].count`.
///
/// Displayed as `{file}:{line}:{column}: {field}: {message}`, leaving out the parts that are
/// unknown.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SceneError {
    /// The scene file.
    pub file: PathBuf,
    /// Line of the offending text, counted from 1.
    pub line: Option<usize>,
    /// Column of the offending text on that line, counted from 1 in characters.
    pub column: Option<usize>,
    /// Path of the offending field, e.g. `agents[3].radius`.
    pub field: Option<String>,
    /// What is wrong and, where it helps, what was expected.
    pub message: String,
}

impl SceneError {
    /// An error about `file` as a whole.
    pub fn new(file: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        SceneError {
            file: file.into(),
            line: None,
            column: None,
            field: None,
            message: message.into(),
        }
    }

    /// The same error, pinned to a field path.
    pub fn in_field(mut self, field: impl Into<String>) -> Self {
        self.field = Some(field.into());
        self
    }

    /// The same error, pinned to a line and column (both from 1).
    pub fn at(mut self, line: usize, column: usize) -> Self {
        self.line = Some(line);
        self.column = Some(column);
        self
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
            if let Some(column) = self.column {
                write!(f, ":{column}")?;
            }
        }
        f.write_str(": ")?;
        if let Some(field) = &self.field {
            write!(f, "{}: ", capped(field))?;
        }
        f.write_str(&cap_quotes(&self.message))
    }
}

/// Most characters of the file's own text an error quotes in one place: a 10 MB key is
/// shown by its start and its length, not echoed whole.
pub(crate) const MAX_QUOTED_CHARS: usize = 200;

/// `text` cut to its first [`MAX_QUOTED_CHARS`] characters and its length, if longer.
fn capped(text: &str) -> std::borrow::Cow<'_, str> {
    match text.char_indices().nth(MAX_QUOTED_CHARS) {
        None => text.into(),
        Some((cut, _)) => format!(
            "{}… ({} characters in all)",
            &text[..cut],
            text.chars().count()
        )
        .into(),
    }
}

/// `message` with every `quoted` part capped (see [`capped`]).
fn cap_quotes(message: &str) -> std::borrow::Cow<'_, str> {
    if message.len() <= MAX_QUOTED_CHARS {
        return message.into();
    }
    let parts: Vec<&str> = message.split('`').collect();
    let mut out = String::with_capacity(message.len().min(4 * MAX_QUOTED_CHARS));
    for (i, part) in parts.iter().enumerate() {
        if i > 0 {
            out.push('`');
        }
        // Odd parts are inside backquotes (when they close).
        if i % 2 == 1 && i + 1 < parts.len() {
            out.push_str(&capped(part));
        } else {
            out.push_str(part);
        }
    }
    out.into()
}

impl std::error::Error for SceneError {}

/// Rewrites a serde message into plainer words: the nearest valid name for an unknown field
/// or value, and Rust type names replaced by what the file must contain. `path` is where
/// serde's path tracking put the error (`defaults.radus` for an unknown field `radus`,
/// `defaults.navigation` for an unknown value of `navigation`).
pub(crate) fn explain_serde_message(message: &str, path: &str) -> String {
    let names: Vec<&str> = message.split('`').skip(1).step_by(2).collect();
    let parent = path.rsplit_once('.').map_or("", |(p, _)| p);
    for (prefix, what, place) in [
        ("unknown field `", "field", parent),
        ("unknown variant `", "value", path),
    ] {
        let place = if place.is_empty() {
            "at the top level".to_string()
        } else {
            format!("in {place}")
        };
        if message.starts_with(prefix) && !names.is_empty() {
            let got = names[0];
            let valid = &names[1..];
            let head = format!("unknown {what} `{got}` {place}");
            return match nearest(got, valid) {
                Some(best) => format!("{head}, did you mean `{best}`?"),
                None if valid.is_empty() => format!("{head}; it takes no fields"),
                None => format!(
                    "{head}; expected one of {}",
                    valid
                        .iter()
                        .map(|v| format!("`{v}`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            };
        }
    }
    if let Some(rest) = message.strip_prefix("missing field ") {
        return format!("missing required field {rest}");
    }
    // serde names the Rust type a table is read into; the file only needs a table.
    let message = match message.find("expected struct Raw") {
        Some(at) => format!("{}expected a table of named fields", &message[..at]),
        None => message.to_owned(),
    };
    message
        .replace("expected f32", "expected a number")
        .replace("expected u32", "expected a whole number >= 0")
        .replace("expected u64", "expected a whole number >= 0")
        .replace("expected a boolean", "expected true or false")
}

/// The valid name closest to `got`, if any is close enough to be a likely typo.
pub(crate) fn nearest<'a>(got: &str, valid: &[&'a str]) -> Option<&'a str> {
    valid
        .iter()
        .map(|v| (strsim::damerau_levenshtein(got, v), *v))
        .filter(|(d, v)| *d <= (v.len().max(got.len()) / 3).max(1) || v.starts_with(got))
        .min_by_key(|(d, _)| *d)
        .map(|(_, v)| v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_leaves_out_unknown_parts() {
        let e = SceneError::new("a.toml", "bad");
        assert_eq!(e.to_string(), "a.toml: bad");
        let e = SceneError::new("a.toml", "must be > 0, got -1")
            .in_field("agents[3].radius")
            .at(12, 10);
        assert_eq!(
            e.to_string(),
            "a.toml:12:10: agents[3].radius: must be > 0, got -1"
        );
    }

    #[test]
    fn unknown_names_get_the_nearest_valid_one() {
        let m = explain_serde_message(
            "unknown field `radus`, expected one of `radius`, `max_speed`",
            "defaults.radus",
        );
        assert_eq!(
            m,
            "unknown field `radus` in defaults, did you mean `radius`?"
        );
        let m = explain_serde_message(
            "unknown field `zzz`, expected `radius` or `max_speed`",
            "zzz",
        );
        assert_eq!(
            m,
            "unknown field `zzz` at the top level; expected one of `radius`, `max_speed`"
        );
        let m = explain_serde_message(
            "unknown variant `flowfield`, expected one of `direct`, `roadmap`, `flow_field`",
            "defaults.navigation",
        );
        assert!(m.ends_with("did you mean `flow_field`?"), "{m}");
        assert_eq!(
            explain_serde_message("invalid type: string \"a\", expected f32", "x"),
            "invalid type: string \"a\", expected a number"
        );
    }
}
