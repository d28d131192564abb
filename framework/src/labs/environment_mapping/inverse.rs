//! The directions of the 2D maps' texels: the inverses of the dual paraboloid
//! and of the latitude-longitude map, with which the scaffold makes those maps
//! (the student's tasks go the other way, from a direction to its texel).

use glam::{DVec2, DVec3};

/// The unit direction at `st` of the dual paraboloid's map `face` (0 front,
/// 1 back), `None` off its disc.
pub fn dual_paraboloid_direction(face: usize, st: DVec2) -> Option<DVec3> {
    let p = st * 2.0 - 1.0;
    let q = p.length_squared();
    (q <= 1.0).then(|| {
        let z = (1.0 - q) / (1.0 + q) * if face == 0 { 1.0 } else { -1.0 };
        (p * 2.0 / (1.0 + q)).extend(z)
    })
}

/// The inverse of [`crate::envmap::directions::lat_long`].
pub fn lat_long_direction(st: DVec2) -> DVec3 {
    let (phi, theta) = (
        (st.x - 0.5) * std::f64::consts::TAU,
        st.y * std::f64::consts::PI,
    );
    DVec3::new(
        theta.sin() * phi.sin(),
        theta.cos(),
        -theta.sin() * phi.cos(),
    )
}
