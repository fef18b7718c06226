//! Names of the bodies, joints, sites and actuators in the exported model, shared by the
//! writer and by the state conversion. Legs are numbered 1 to 6, as in the contract's
//! `l1..l6`.

/// Ring 1's body.
pub const RING1: &str = "ring1";
/// Ring 2's body.
pub const RING2: &str = "ring2";
/// Ring 1's free joint (only when the base is held by springs).
pub const RING1_FREE: &str = "ring1_free";
/// Ring 2's free joint.
pub const RING2_FREE: &str = "ring2_free";

/// Cylinder body of leg `i` (0-based index).
pub fn cylinder(i: usize) -> String {
    format!("leg{}_cylinder", i + 1)
}

/// Rod body of leg `i`.
pub fn rod(i: usize) -> String {
    format!("leg{}_rod", i + 1)
}

/// The universal joint's hinges of leg `i`: `k = 1` turns about the axis fixed in ring 1,
/// `k = 2` about the axis fixed in the cylinder.
pub fn hinge(i: usize, k: usize) -> String {
    format!("leg{}_u{k}", i + 1)
}

/// The slide joint of leg `i`; its position is the leg length (joint centre to joint
/// centre).
pub fn slide(i: usize) -> String {
    format!("leg{}_slide", i + 1)
}

/// The actuator of leg `i`.
pub fn actuator(i: usize) -> String {
    format!("leg{}", i + 1)
}

/// The spherical joint (an `equality connect`) of leg `i`.
pub fn spherical(i: usize) -> String {
    format!("leg{}_spherical", i + 1)
}

/// Site at the rod tip of leg `i` (the spherical joint's centre on the rod).
pub fn tip_site(i: usize) -> String {
    format!("leg{}_tip", i + 1)
}

/// Site at `a_i` on ring 1.
pub fn base_site(i: usize) -> String {
    format!("ring1_a{}", i + 1)
}

/// Site at `b_i` on ring 2.
pub fn platform_site(i: usize) -> String {
    format!("ring2_b{}", i + 1)
}

/// Spring `j` (0-based) of a base held by springs, a spatial tendon.
pub fn spring(j: usize) -> String {
    format!("spring{}", j + 1)
}

/// Fixed end of spring `j`.
pub fn spring_anchor(j: usize) -> String {
    format!("spring{}_anchor", j + 1)
}

/// Ring-1 end of spring `j`.
pub fn spring_attachment(j: usize) -> String {
    format!("spring{}_attachment", j + 1)
}
