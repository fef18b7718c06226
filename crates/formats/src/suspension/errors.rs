//! A library error about a suspension scenario's values, its field named as in the file
//! and placed at its line.

use crate::reader::{range_message, Doc};
use crate::FormatError;
use stewart_suspension::SuspensionError;

/// The field an error names (empty when it names none) and its message.
pub(super) fn parts(e: &SuspensionError) -> (String, String) {
    match e {
        SuspensionError::Invalid { field, value, why } => {
            (field.clone(), range_message(field, *value, why))
        }
        SuspensionError::Layout { field, why } => (field.clone(), format!("{field}: {why}")),
        other => (String::new(), other.to_string()),
    }
}

/// `e` at the line of its field in `doc`.
pub(crate) fn located(doc: &Doc, e: SuspensionError) -> FormatError {
    let (field, message) = parts(&e);
    doc.error(doc.line_of_field(&field), message)
}
