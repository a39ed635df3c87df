//! From TOML or JSON text to the file schema, with syntax and type errors placed at their
//! line and column and named by field path.

use crate::error::{explain_serde_message, SceneError};
use crate::locate::Source;
use crate::schema::RawScene;
use std::path::Path;
use toml::de::DeTable;

fn field_of(path: &serde_path_to_error::Path) -> String {
    let p = path.to_string();
    if p == "." {
        String::new()
    } else {
        p
    }
}

/// Parses a TOML scene.
pub(crate) fn toml<'t>(
    file: &'t Path,
    text: &'t str,
) -> Result<(RawScene, Source<'t>), SceneError> {
    let root = DeTable::parse(text).map_err(|e| {
        let offset = e.span().map_or(0, |s| s.start);
        Source::json(file, text).error_at(offset, format!("TOML syntax error: {}", e.message()))
    })?;
    let src = Source::toml(file, text, root.clone());
    let de = toml::Deserializer::from(root);
    match serde_path_to_error::deserialize::<_, RawScene>(de) {
        Ok(raw) => Ok((raw, src)),
        Err(e) => {
            let field = field_of(e.path());
            let inner = e.into_inner();
            let message = explain_serde_message(inner.message(), &field);
            let mut err = match inner.span() {
                Some(span) => src.error_at(span.start, message),
                None => src.error(&field, message),
            };
            if !field.is_empty() {
                err = err.in_field(field);
            }
            Err(err)
        }
    }
}

/// A serde_json error as a scene error; `field` is serde's path to it, if known.
fn json_error(file: &Path, field: &str, e: &serde_json::Error) -> SceneError {
    let full = e.to_string();
    let suffix = format!(" at line {} column {}", e.line(), e.column());
    let bare = full.strip_suffix(&suffix).unwrap_or(&full);
    let message = match e.classify() {
        serde_json::error::Category::Syntax | serde_json::error::Category::Eof => {
            format!("JSON syntax error: {bare}")
        }
        _ => explain_serde_message(bare, field),
    };
    let mut err = SceneError::new(file, message);
    if e.line() > 0 {
        err = err.at(e.line(), e.column().max(1));
    }
    if !field.is_empty() {
        err = err.in_field(field);
    }
    err
}

/// Parses a JSON scene.
pub(crate) fn json<'t>(
    file: &'t Path,
    text: &'t str,
) -> Result<(RawScene, Source<'t>), SceneError> {
    let mut de = serde_json::Deserializer::from_str(text);
    let raw = serde_path_to_error::deserialize::<_, RawScene>(&mut de)
        .map_err(|e| json_error(file, &field_of(e.path()), e.inner()))?;
    de.end().map_err(|e| json_error(file, "", &e))?;
    Ok((raw, Source::json(file, text)))
}
