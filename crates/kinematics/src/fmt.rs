//! Numbers in messages (the formatter lives in `stewart-multibody`, the crate every
//! other one builds on, so that all the errors print numbers alike).
//!
//! ```
//! use stewart_kinematics::fmt::number;
//! assert_eq!(number(1e300), "1e300");
//! assert_eq!(number(0.45), "0.45");
//! ```

pub use stewart_multibody::fmt::number;
