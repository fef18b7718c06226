//! The file formats of `stewart`: every file the toolkit reads, parsed, bounded and
//! validated in one place, so that a file means the same thing to every front end (the
//! command line, the Python package, the on-line controller).
//!
//! The modules are in three layers, and a module uses only modules below it (none is used
//! in return by a module it uses):
//!
//! 1. **The shared layer**, which knows no file kind:
//!    * [`text`]: reading input with a size cap that stops as soon as it is passed, and
//!      quoting input in messages without echoing unbounded text.
//!    * [`error`]: the one error type, [`FormatError`], naming the file and the line.
//!    * `reader`: the TOML reader, table by table and key by key, that keeps the line of
//!      every field read ([`Lines`]) and refuses the keys it was not asked for.
//!    * `names`: the `name` and `description` keys of the scenarios and their bound.
//!    * [`builtin`]: the built-in scenarios and the `--scenario` rule.
//! 2. **One reader per file kind**, over the shared layer:
//!    * `geometry_keys`: the geometry keys (`[joints]` or `[rings]`, `[actuators]`) of a
//!      geometry file or of a scenario's `[robot]`.
//!    * [`structure`]: structure files and a climbing scenario's `[structure]`.
//!    * [`climb`]: climbing scenarios (with `geometry_keys` and [`structure`]).
//!    * [`suspension`]: suspension scenarios, one stage per table (with `geometry_keys`).
//!    * [`export`]: the MuJoCo model of a suspension scenario (with the sections
//!      [`suspension`] reads).
//!    * [`batch`]: the tables of `stewart fk --batch`, rows of leg lengths as CSV text or
//!      `.npy` arrays in, poses out.
//! 3. **Across kinds**, on top: [`geometry`], the geometry of a geometry file or of any
//!    scenario, whose other tables the reader of its kind reads and checks.
//!
//! Every table and key of every file is known or refused with its line and the names the
//! table knows; every message names the file, the line, the field as written and its
//! value. The limits are listed in `docs/files.md`.
//!
//! ```
//! use stewart_formats::text::quote;
//! assert_eq!(quote("lenght"), "\"lenght\"");
//! assert!(quote(&"x".repeat(10_000)).len() < 100);
//! let e = stewart_formats::structure::parse("kind = \"straight\"\nlenght = 3\n", "t.toml")
//!     .unwrap_err();
//! assert!(e.to_string().starts_with("t.toml: line 2: unknown key lenght"));
//! ```

#![warn(missing_docs)]

pub mod batch;
pub mod builtin;
pub mod climb;
pub mod error;
pub mod export;
pub mod geometry;
mod geometry_keys;
mod names;
mod reader;
pub mod structure;
pub mod suspension;
pub mod text;

pub use error::{FormatError, Located};
pub use reader::Lines;
