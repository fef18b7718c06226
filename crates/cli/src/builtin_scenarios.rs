//! The built-in scenario files, each embedded once, and which command reads which.
//!
//! `climb` takes the climbing scenarios by name (`--scenario pipe`); `suspension` runs
//! the FAST-like feed support when no file is given; `export mjcf` takes the suspension
//! scenarios by name (`--scenario fast-feed`).

/// The FAST-like feed support: the receiver platform on the cable-suspended cabin.
pub const FAST_FEED: &str = include_str!("../../../scenarios/fast-feed.toml");

/// The climbing scenarios, by name; the first is the default climb.
pub const CLIMBING: [(&str, &str); 5] = [
    ("palm", include_str!("../../../scenarios/palm.toml")),
    ("pipe", include_str!("../../../scenarios/pipe.toml")),
    ("elbow", include_str!("../../../scenarios/elbow.toml")),
    ("helix", include_str!("../../../scenarios/helix.toml")),
    (
        "random-palm",
        include_str!("../../../scenarios/random-palm.toml"),
    ),
];

/// The suspension scenarios, by name; the first is the default run.
pub const SUSPENSION: [(&str, &str); 1] = [("fast-feed", FAST_FEED)];

/// The text of scenario `name` in `set`, if there is one.
pub fn find(set: &[(&'static str, &'static str)], name: &str) -> Option<&'static str> {
    set.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// How messages name built-in scenario `name`.
pub fn origin(name: &str) -> String {
    format!("built-in scenario {name}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_found() {
        let all: Vec<&str> = CLIMBING
            .iter()
            .chain(&SUSPENSION)
            .map(|(n, _)| *n)
            .collect();
        for (k, name) in all.iter().enumerate() {
            assert!(!all[..k].contains(name), "{name} twice");
        }
        assert_eq!(find(&CLIMBING, "pipe"), Some(CLIMBING[1].1));
        assert_eq!(find(&SUSPENSION, "fast-feed"), Some(FAST_FEED));
        assert_eq!(find(&CLIMBING, "fast-feed"), None);
        assert_eq!(find(&SUSPENSION, "palm"), None);
    }
}
