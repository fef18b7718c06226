//! The built-in scenarios, each embedded once, and the one rule that turns a
//! `--scenario X` argument into a built-in or a file, for every command.
//!
//! **The rule.** `X` names a file when it contains a path separator (`/`, or `\` on
//! Windows) or ends in `.toml`. Otherwise `X` must be the name of a built-in scenario of
//! the command; if a file named `X` also exists in the working directory, the clash is
//! refused with a message that says how to pick either (`./X` for the file).
//!
//! ```
//! use stewart_formats::builtin::{resolve, Family, Source};
//! assert!(matches!(resolve("pipe".as_ref(), Family::Climbing, |_| false),
//!     Ok(Source::Builtin(b)) if b.name == "pipe"));
//! assert!(matches!(resolve("./pipe".as_ref(), Family::Climbing, |_| true), Ok(Source::File(_))));
//! let e = resolve("pipe".as_ref(), Family::Climbing, |_| true).unwrap_err().to_string();
//! assert!(e.contains("./pipe"), "{e}");
//! ```

use crate::error::Result;
use crate::FormatError;
use std::path::{Path, PathBuf};

/// A built-in scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Builtin {
    /// Its name (`--scenario NAME`).
    pub name: &'static str,
    /// Its TOML text.
    pub text: &'static str,
}

impl Builtin {
    /// How messages name it: `built-in scenario NAME`.
    pub fn origin(&self) -> String {
        format!("built-in scenario {}", self.name)
    }
}

/// The FAST-like feed support: the receiver platform on the cable-suspended cabin.
pub const FAST_FEED: &str = include_str!(concat!(env!("STEWART_SCENARIOS_DIR"), "/fast-feed.toml"));

/// The climbing scenarios; the first is the default climb.
pub const CLIMBING: [Builtin; 5] = [
    Builtin {
        name: "palm",
        text: include_str!(concat!(env!("STEWART_SCENARIOS_DIR"), "/palm.toml")),
    },
    Builtin {
        name: "pipe",
        text: include_str!(concat!(env!("STEWART_SCENARIOS_DIR"), "/pipe.toml")),
    },
    Builtin {
        name: "elbow",
        text: include_str!(concat!(env!("STEWART_SCENARIOS_DIR"), "/elbow.toml")),
    },
    Builtin {
        name: "helix",
        text: include_str!(concat!(env!("STEWART_SCENARIOS_DIR"), "/helix.toml")),
    },
    Builtin {
        name: "random-palm",
        text: include_str!(concat!(env!("STEWART_SCENARIOS_DIR"), "/random-palm.toml")),
    },
];

/// The suspension scenarios (`suspension`, `export mjcf`); the first is the default run.
pub const SUSPENSION: [Builtin; 3] = [
    Builtin {
        name: "fast-feed",
        text: FAST_FEED,
    },
    Builtin {
        name: "fast-feed-tracking",
        text: include_str!(concat!(
            env!("STEWART_SCENARIOS_DIR"),
            "/fast-feed-tracking.toml"
        )),
    },
    Builtin {
        name: "fast-feed-chain",
        text: include_str!(concat!(
            env!("STEWART_SCENARIOS_DIR"),
            "/fast-feed-chain.toml"
        )),
    },
];

/// Which built-ins a command takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Family {
    /// `climb` and `climb sweep`.
    Climbing,
    /// `suspension` and `export mjcf`.
    Suspension,
}

impl Family {
    /// The built-ins of the family; the first is the default.
    pub fn all(self) -> &'static [Builtin] {
        match self {
            Family::Climbing => &CLIMBING,
            Family::Suspension => &SUSPENSION,
        }
    }

    /// The family's default scenario.
    pub fn default_scenario(self) -> Builtin {
        self.all()[0]
    }

    fn other(self) -> Family {
        match self {
            Family::Climbing => Family::Suspension,
            Family::Suspension => Family::Climbing,
        }
    }

    fn what(self) -> &'static str {
        match self {
            Family::Climbing => "climbing",
            Family::Suspension => "suspension",
        }
    }
}

/// The built-in scenario `name` of `family`, if there is one.
pub fn find(family: Family, name: &str) -> Option<Builtin> {
    family.all().iter().copied().find(|b| b.name == name)
}

/// What a `--scenario` argument names.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Source {
    /// A built-in scenario.
    Builtin(Builtin),
    /// A file.
    File(PathBuf),
}

/// Whether `arg` is written as a file (see the module documentation).
pub fn names_a_file(arg: &Path) -> bool {
    match arg.to_str() {
        None => true,
        Some(s) => s.contains('/') || s.contains(std::path::MAIN_SEPARATOR) || s.ends_with(".toml"),
    }
}

/// Applies the rule to `arg`; `exists` tells whether a file of that name is in the working
/// directory (use [`resolve_here`] for the real one).
pub fn resolve(arg: &Path, family: Family, exists: impl Fn(&Path) -> bool) -> Result<Source> {
    if names_a_file(arg) {
        return Ok(Source::File(arg.to_path_buf()));
    }
    let name = arg.to_str().unwrap_or_default();
    let q = crate::text::quote(name);
    let names: Vec<&str> = family.all().iter().map(|b| b.name).collect();
    match find(family, name) {
        Some(_) if exists(arg) => Err(FormatError::at(
            "--scenario",
            None,
            format!(
                "{q} is both a built-in scenario and a file in the working directory: \
                 write ./{name} for the file, or rename the file to use the built-in"
            ),
        )),
        Some(b) => Ok(Source::Builtin(b)),
        None => {
            let file = if exists(arg) {
                format!(" (for the file of that name write ./{name})")
            } else {
                String::new()
            };
            let other = find(family.other(), name)
                .map(|_| format!("; {q} is a {} scenario", family.other().what()))
                .unwrap_or_default();
            Err(FormatError::at(
                "--scenario",
                None,
                format!(
                    "{q} is not a built-in {} scenario ({}){other}; a file is named by a path \
                     with a separator or a .toml suffix{file}",
                    family.what(),
                    names.join(", ")
                ),
            ))
        }
    }
}

/// [`resolve`] against the working directory.
pub fn resolve_here(arg: &Path, family: Family) -> Result<Source> {
    resolve(arg, family, |p| std::fs::symlink_metadata(p).is_ok())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_found_in_their_family_only() {
        let all: Vec<&str> = CLIMBING.iter().chain(&SUSPENSION).map(|b| b.name).collect();
        for (k, name) in all.iter().enumerate() {
            assert!(!all[..k].contains(name), "{name} twice");
        }
        assert_eq!(find(Family::Climbing, "pipe"), Some(CLIMBING[1]));
        assert_eq!(
            find(Family::Suspension, "fast-feed").map(|b| b.text),
            Some(FAST_FEED)
        );
        assert_eq!(find(Family::Climbing, "fast-feed"), None);
    }

    #[test]
    fn the_rule() {
        let file = |s: &str| resolve(s.as_ref(), Family::Suspension, |_| false);
        assert_eq!(file("a.toml").unwrap(), Source::File("a.toml".into()));
        assert_eq!(
            file("dir/fast-feed").unwrap(),
            Source::File("dir/fast-feed".into())
        );
        assert_eq!(file("fast-feed").unwrap(), Source::Builtin(SUSPENSION[0]));
        let e = file("palm").unwrap_err().to_string();
        assert_eq!(
            e,
            "--scenario: \"palm\" is not a built-in suspension scenario (fast-feed, fast-feed-tracking, fast-feed-chain); \"palm\" is a climbing scenario; a file is named by a path with a separator or a .toml suffix"
        );
        let e = resolve("fast-feed".as_ref(), Family::Suspension, |_| true)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("both a built-in scenario and a file") && e.contains("./fast-feed"),
            "{e}"
        );
        let e = resolve("mine".as_ref(), Family::Climbing, |_| true)
            .unwrap_err()
            .to_string();
        assert!(e.contains("write ./mine"), "{e}");
    }
}
