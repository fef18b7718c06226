//! The `name` and `description` keys of a scenario (climbing or suspension) and their
//! bound, read alike by every scenario kind.

use crate::error::Result;
use crate::reader::Section;
use crate::text::quote;

/// Longest `name` and `description`, characters.
pub const MAX_NAME_CHARS: usize = 200;

/// The optional text key `key` of `root` (`name`, `description`), refused at its line when
/// it is longer than [`MAX_NAME_CHARS`].
pub(crate) fn opt_name(root: &mut Section<'_>, key: &'static str) -> Result<Option<String>> {
    match root.opt_str(key)? {
        None => Ok(None),
        Some((v, line)) if v.chars().count() > MAX_NAME_CHARS => Err(root.doc().error(
            line,
            format!(
                "{key} = {} is {} characters long, at most {MAX_NAME_CHARS}",
                quote(v),
                v.chars().count()
            ),
        )),
        Some((v, _)) => Ok(Some(v.to_string())),
    }
}
