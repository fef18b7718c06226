//! Published instances, for tests, benchmarks and users who want to check a solver.

use nalgebra::Vector3;

/// Dietmaier's 6-6 platform whose forward kinematics has 40 real solutions (P. Dietmaier,
/// "The Stewart-Gough platform of general geometry can have 40 real postures", Advances in
/// Robot Kinematics: Analysis and Control, Kluwer, 1998, pp. 7–16), in the six-decimal
/// values in which the example circulates: `(base, platform, lengths)`.
///
/// ```
/// let (base, platform, lengths) = stewart_kinematics::assembly::published::dietmaier();
/// assert_eq!(lengths[0], 1.0);
/// assert_eq!(base[0], platform[0]);
/// ```
pub fn dietmaier() -> ([Vector3<f64>; 6], [Vector3<f64>; 6], [f64; 6]) {
    let base = [
        [0.0, 0.0, 0.0],
        [1.107915, 0.0, 0.0],
        [0.549094, 0.756063, 0.0],
        [0.735077, -0.223935, 0.525991],
        [0.514188, -0.526063, -0.368418],
        [0.590473, 0.094733, -0.205018],
    ]
    .map(Vector3::from);
    let platform = [
        [0.0, 0.0, 0.0],
        [0.542805, 0.0, 0.0],
        [0.956919, -0.528915, 0.0],
        [0.665885, -0.353482, 1.402538],
        [0.478359, 1.158742, 0.107672],
        [-0.137087, -0.235121, 0.353913],
    ]
    .map(Vector3::from);
    let lengths = [1.0, 0.645275, 1.086284, 1.503439, 1.281933, 0.771071];
    (base, platform, lengths)
}
