//! `joint_transform` of URDF (placement) joints: the axis-aligned fast path (±x, ±y, ±z)
//! against Rodrigues' formula (`Rotation3::from_axis_angle`), over random placements and
//! angles; a wrong fast path (the sign of the axis ignored) is caught.

use crate::common::proptest_config;

use dynbook::dynamics::{JointGeometry, NumericJoint, joint_transform};
use dynbook::robot::JointKind;
use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use proptest::prelude::*;

fn config() -> ProptestConfig {
    proptest_config::config("joint_transforms", 256)
}

fn placement_joint(rotation: Matrix3<f64>, axis: Vector3<f64>) -> NumericJoint {
    NumericJoint {
        name: "j".into(),
        kind: JointKind::Revolute,
        geometry: JointGeometry::Placement {
            rotation,
            translation: Vector3::new(0.1, -0.2, 0.3),
            axis,
        },
        axis,
        axis_point: Vector3::zeros(),
        motor: None,
        friction_coefficients: None,
        rotor_inertia: 0.0,
        damping: 0.0,
    }
}

/// The definition `R · Rot(axis, q)` by Rodrigues' formula.
fn reference(rotation: &Matrix3<f64>, axis: &Vector3<f64>, q: f64) -> Matrix3<f64> {
    rotation * Rotation3::from_axis_angle(&Unit::new_unchecked(*axis), q).matrix()
}

proptest! {
    #![proptest_config(config())]

    /// Every axis-aligned axis and a general one give `R · Rot(axis, q)` to rounding
    /// (entries of rotations are ≤ 1: 1e-14 absolute is a few ulps of the products).
    #[test]
    fn placement_rotation_matches_rodrigues(
        e in [-3.2..3.2f64, -3.2..3.2f64, -3.2..3.2f64],
        q in -7.0..7.0f64,
        general in [-1.0..1.0f64, -1.0..1.0f64, 0.1..1.0f64],
    ) {
        let rotation = Rotation3::from_euler_angles(e[0], e[1], e[2]).into_inner();
        let mut axes: Vec<Vector3<f64>> = (0..3)
            .flat_map(|i| [1.0, -1.0].map(|s| Vector3::ith(i, s)))
            .collect();
        axes.push(Vector3::from(general).normalize());
        for axis in axes {
            let (r, p) = joint_transform(&placement_joint(rotation, axis), q);
            let err = (r - reference(&rotation, &axis, q)).amax();
            prop_assert!(err < 1e-14, "axis {axis:?}: error {err:e}");
            prop_assert_eq!(p, Vector3::new(0.1, -0.2, 0.3));
        }
    }
}

/// The comparison catches a fast path that drops the sign of a negative axis.
#[test]
fn wrong_axis_sign_is_caught() {
    let rotation = Rotation3::from_euler_angles(0.3, -0.5, 1.1).into_inner();
    let axis = -Vector3::y();
    let (r, _) = joint_transform(&placement_joint(rotation, axis), 0.7);
    assert!((r - reference(&rotation, &axis, 0.7)).amax() < 1e-14);
    assert!((r - reference(&rotation, &-axis, 0.7)).amax() > 0.1);
}
