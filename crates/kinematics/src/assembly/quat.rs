//! Quaternion products with complex entries, `(w, x, y, z)`.

use super::study::Quat;

/// The product `p q`.
pub(super) fn mul(p: &Quat, q: &Quat) -> Quat {
    [
        p[0] * q[0] - p[1] * q[1] - p[2] * q[2] - p[3] * q[3],
        p[0] * q[1] + p[1] * q[0] + p[2] * q[3] - p[3] * q[2],
        p[0] * q[2] - p[1] * q[3] + p[2] * q[0] + p[3] * q[1],
        p[0] * q[3] + p[1] * q[2] - p[2] * q[1] + p[3] * q[0],
    ]
}

/// The quaternion conjugate `(w, −x, −y, −z)` (not the complex conjugate).
pub(super) fn conj(q: &Quat) -> Quat {
    [q[0], -q[1], -q[2], -q[3]]
}
