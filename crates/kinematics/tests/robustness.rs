//! Solvers and constructors never panic, whatever the numbers.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use stewart_kinematics::{builtin_cpr, fk, leg_lengths, Geometry, LegLimits};

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(-f64::INFINITY),
        Just(0.0),
        Just(f64::MIN_POSITIVE),
        Just(1e300),
        -10.0..10.0f64,
        any::<f64>(),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn newton_and_constraints_never_panic(l in prop::array::uniform6(any_f64()), g in prop::array::uniform6(any_f64())) {
        let geo = builtin_cpr();
        let guess = Isometry3::from_parts(
            Translation3::new(g[0], g[1], g[2]),
            UnitQuaternion::from_euler_angles(g[3], g[4], g[5]),
        );
        let opts = fk::NewtonOptions::default();
        for guess in [guess, geo.home_pose()] {
            if let Ok(s) = fk::newton(&geo, &l, &guess, &opts) {
                // An answer is always a true answer.
                let back = leg_lengths(&geo, &s.pose);
                for i in 0..6 {
                    prop_assert!((back[i] - l[i]).abs() <= 1e-12);
                }
            }
            if let Ok(s) = fk::constraints(&geo, &l, &guess, &opts) {
                let back = leg_lengths(&geo, &s.pose);
                for i in 0..6 {
                    prop_assert!((back[i] - l[i]).abs() <= 1e-12);
                }
            }
        }
    }

    #[test]
    fn geometry_constructor_never_panics(v in prop::array::uniform12(prop::array::uniform3(any_f64())), lim in (any_f64(), any_f64())) {
        let base: [Vector3<f64>; 6] = std::array::from_fn(|i| Vector3::from(v[i]));
        let platform: [Vector3<f64>; 6] = std::array::from_fn(|i| Vector3::from(v[6 + i]));
        let _ = Geometry::new(base, platform, Some(LegLimits { min: lim.0, max: lim.1 }));
        let _ = LegLimits::new(lim.0, lim.1);
    }
}
