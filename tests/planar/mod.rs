//! Planar test glue: the laws take points in R^3 (a planar team has third
//! entries 0). Tests written in the plane lift their points on the way in
//! and check, on the way out, that every third entry stayed exactly 0.
#![allow(dead_code)]

pub type P2 = [f64; 2];
pub type P3 = [f64; 3];

pub fn p3(p: P2) -> P3 {
    [p[0], p[1], 0.0]
}

pub fn lift(x: &[P2]) -> Vec<P3> {
    x.iter().copied().map(p3).collect()
}

/// The plane's entries; panics if a law moved a planar team off the plane.
pub fn planar(u: &[P3]) -> Vec<P2> {
    u.iter()
        .map(|v| {
            assert_eq!(v[2], 0.0, "a planar team left the plane: {v:?}");
            [v[0], v[1]]
        })
        .collect()
}

/// A static disc.
pub fn obstacle(center: P2, radius: f64) -> connctl::control::Obstacle {
    connctl::control::Obstacle {
        center: p3(center),
        radius,
        velocity: [0.0; 3],
    }
}
