//! A planar speed limit given as half-planes a_k . u_i <= b_k, the same for
//! every agent: the Robotarium's octagon (rps `barrier_certificates.py`
//! writes eight such rows per robot), or any convex polygon around the
//! origin. Like the disc and the box it is never relaxed, and it holds
//! exactly in the answer.
//!
//! b_k > 0 puts the origin strictly inside, so standing still is always
//! allowed and scaling a velocity toward 0 only moves it inward; normals
//! that leave no angular gap of pi or more bound the polygon, so it has a
//! largest speed (the farthest vertex), which prunes rows as u_max does.

/// A velocity of the team's QP (third entry 0 in the plane).
type P3 = [f64; 3];

/// Most half-planes a speed polygon may have.
pub const MAX_ROWS: usize = 64;

/// Rounding nudges [`SpeedPolygon::limit`] takes before it stops the agent.
const NUDGES: usize = 64;

/// A bounded convex polygon a_k . u <= b_k with b_k > 0.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedPolygon {
    rows: Vec<[f64; 3]>,
    radius: f64,
}

impl SpeedPolygon {
    /// Rows [a_x, a_y, b]; an error says what makes them no speed limit.
    pub fn new(rows: Vec<[f64; 3]>) -> Result<Self, String> {
        if !(3..=MAX_ROWS).contains(&rows.len()) {
            return Err(format!(
                "needs 3 to {MAX_ROWS} rows [a_x, a_y, b], got {}",
                rows.len()
            ));
        }
        for (k, r) in rows.iter().enumerate() {
            if r.iter().any(|v| !v.is_finite()) {
                return Err(format!("row {k} has a non-finite entry"));
            }
            if r[0].hypot(r[1]) == 0.0 {
                return Err(format!("row {k} has a zero normal"));
            }
            if r[2] <= 0.0 {
                return Err(format!(
                    "row {k} has b = {} but every b must be positive (standing still must be allowed)",
                    r[2]
                ));
            }
        }
        let mut angles: Vec<f64> = rows.iter().map(|r| r[1].atan2(r[0])).collect();
        angles.sort_by(f64::total_cmp);
        let wrap = angles[0] + std::f64::consts::TAU - angles[angles.len() - 1];
        let widest = angles.windows(2).map(|w| w[1] - w[0]).fold(wrap, f64::max);
        if widest >= std::f64::consts::PI {
            return Err(
                "the normals leave a half-plane of directions unbounded: the speeds have no limit"
                    .into(),
            );
        }
        let radius = farthest_vertex(&rows);
        Ok(Self { rows, radius })
    }

    /// The rows [a_x, a_y, b].
    pub fn rows(&self) -> &[[f64; 3]] {
        &self.rows
    }

    /// The largest speed the polygon allows (its farthest vertex).
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Scales `u` toward 0 until every row holds exactly after rounding.
    pub fn limit(&self, u: &mut P3) {
        let over = self
            .rows
            .iter()
            .map(|r| (r[0] * u[0] + r[1] * u[1]) / r[2])
            .fold(0.0, f64::max);
        if over <= 1.0 {
            return;
        }
        // 1 / over lands within a few ulps of the boundary; the nudges only
        // undo rounding, so a handful suffice, and standing still (b > 0)
        // always holds should they not.
        let mut f = 1.0 / over;
        for _ in 0..NUDGES {
            let w = [u[0] * f, u[1] * f, u[2]];
            if self.holds(w) {
                *u = w;
                return;
            }
            f *= 1.0 - f64::EPSILON;
        }
        *u = [0.0, 0.0, u[2]];
    }

    /// True when some row is within `tol` (relative to its b) of binding.
    pub fn binds(&self, u: P3, tol: f64) -> bool {
        self.rows
            .iter()
            .any(|r| r[0] * u[0] + r[1] * u[1] >= r[2] * (1.0 - tol))
    }

    fn holds(&self, u: P3) -> bool {
        self.rows.iter().all(|r| r[0] * u[0] + r[1] * u[1] <= r[2])
    }
}

/// The largest norm among the polygon's vertices: intersections of two
/// boundary lines that satisfy every row (O(k^3), k <= [`MAX_ROWS`]).
fn farthest_vertex(rows: &[[f64; 3]]) -> f64 {
    let mut best = 0.0f64;
    for (i, a) in rows.iter().enumerate() {
        for b in &rows[i + 1..] {
            let det = a[0] * b[1] - a[1] * b[0];
            if det.abs() <= 1e-12 * a[0].hypot(a[1]) * b[0].hypot(b[1]) {
                continue;
            }
            let v = [
                (a[2] * b[1] - a[1] * b[2]) / det,
                (a[0] * b[2] - a[2] * b[0]) / det,
            ];
            let inside = rows
                .iter()
                .all(|r| r[0] * v[0] + r[1] * v[1] <= r[2] * (1.0 + 1e-9) + 1e-300);
            if inside {
                best = best.max(v[0].hypot(v[1]));
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// The regular octagon with apothem `a`: facets at k pi / 4.
    fn octagon(a: f64) -> Vec<[f64; 3]> {
        (0..8)
            .map(|k| {
                let t = k as f64 * PI / 4.0;
                [t.cos(), t.sin(), a]
            })
            .collect()
    }

    #[test]
    fn a_regular_octagons_farthest_vertex_is_its_circumradius() {
        // Apothem m cos(pi/8): the Robotarium's octagon, inscribed in the disc of radius m.
        let p = SpeedPolygon::new(octagon(0.2 * (PI / 8.0).cos())).unwrap();
        assert!((p.radius() - 0.2).abs() < 1e-15, "{}", p.radius());
        // Its +x facet pushed out to m: vertices (m, m (sqrt 2 cos(pi/8) - 1)).
        let mut rows = octagon(0.2 * (PI / 8.0).cos());
        rows[0][2] = 0.2;
        let y = 0.2 * (2f64.sqrt() * (PI / 8.0).cos() - 1.0);
        let q = SpeedPolygon::new(rows).unwrap();
        assert!(
            (q.radius() - 0.2f64.hypot(y)).abs() < 1e-15,
            "{}",
            q.radius()
        );
    }

    /// Turned off the axes, no facet normal has a zero entry, so every vertex
    /// comes from the full 2 x 2 determinant: the circumradius stays
    /// apothem / cos(pi/8) at any rotation.
    #[test]
    fn a_turned_octagons_farthest_vertex_is_its_circumradius() {
        for turn in [0.3, 1.0, 2.2] {
            let rows: Vec<[f64; 3]> = octagon(0.5)
                .into_iter()
                .enumerate()
                .map(|(k, r)| {
                    let t = k as f64 * PI / 4.0 + turn;
                    [t.cos(), t.sin(), r[2]]
                })
                .collect();
            let p = SpeedPolygon::new(rows).unwrap();
            let want = 0.5 / (PI / 8.0).cos();
            assert!((p.radius() - want).abs() < 1e-14, "{turn}: {}", p.radius());
        }
    }

    #[test]
    fn limiting_scales_into_the_polygon_exactly_and_leaves_the_inside_alone() {
        let p = SpeedPolygon::new(octagon(1.0)).unwrap();
        let mut u = [3.0, 0.5, 0.0];
        p.limit(&mut u);
        assert!(p.holds(u) && p.binds(u, 1e-12));
        // Along its direction: 3 / (3 cos 0 + 0.5 sin 0) = 1/3.
        assert!((u[0] - 1.0).abs() < 1e-15 && (u[1] - 0.5 / 3.0).abs() < 1e-15);
        let mut inside = [0.3, -0.2, 0.0];
        p.limit(&mut inside);
        assert_eq!(inside, [0.3, -0.2, 0.0]);
        assert!(!p.binds(inside, 1e-6));
    }

    /// After limiting, every row holds exactly in floating point, with the
    /// rows' arithmetic done here rather than by the polygon; the one-shot
    /// scale 1 / over overshoots some of these directions by an ulp, so the
    /// nudges are exercised.
    #[test]
    fn limited_speeds_meet_every_row_exactly_in_floating_point() {
        let rows = octagon(0.2 * (PI / 8.0).cos());
        let p = SpeedPolygon::new(rows.clone()).unwrap();
        let dot = |r: &[f64; 3], u: &P3| r[0] * u[0] + r[1] * u[1];
        let mut overshoots = 0;
        for k in 0..4000 {
            let t = 0.1 + k as f64 * 0.001_570_8;
            let s = 0.3 + (k % 17) as f64 * 0.37;
            let mut u = [s * t.cos(), s * t.sin(), 0.0];
            let over = rows.iter().map(|r| dot(r, &u) / r[2]).fold(0.0, f64::max);
            let f = 1.0 / over;
            let once = [u[0] * f, u[1] * f, 0.0];
            overshoots += rows.iter().any(|r| dot(r, &once) > r[2]) as usize;
            p.limit(&mut u);
            for r in &rows {
                assert!(dot(r, &u) <= r[2], "{k}: {u:?} breaks {r:?}");
            }
            assert!(
                rows.iter().any(|r| dot(r, &u) >= r[2] * (1.0 - 1e-12)),
                "{k}: {u:?} stopped short of the boundary"
            );
        }
        assert!(overshoots > 0, "no direction needed a nudge");
    }

    #[test]
    fn limiting_divides_each_row_by_its_own_offset() {
        // Unit facets except the one at pi/4, pulled in to 0.5: (2, 2) meets
        // it first (2 sqrt 2 / 0.5 against 2 / 1) and lands on its foot,
        // (0.5 / sqrt 2, 0.5 / sqrt 2). A regular octagon is symmetric under
        // y -> -y, which hides a sign slip in the dot product; this one is not.
        let mut rows = octagon(1.0);
        rows[1][2] = 0.5;
        let p = SpeedPolygon::new(rows).unwrap();
        let mut u = [2.0, 2.0, 0.0];
        p.limit(&mut u);
        let want = 0.5 / 2f64.sqrt();
        assert!(
            (u[0] - want).abs() < 1e-15 && (u[1] - want).abs() < 1e-15,
            "{u:?}"
        );
        assert!(p.holds(u) && p.binds(u, 1e-12));
    }

    #[test]
    fn rows_that_are_no_speed_limit_are_refused_with_why() {
        let half: Vec<[f64; 3]> = (0..4)
            .map(|k| {
                let t = k as f64 * PI / 3.0;
                [t.cos(), t.sin(), 1.0]
            })
            .collect();
        assert!(SpeedPolygon::new(half).unwrap_err().contains("unbounded"));
        let mut rows = octagon(1.0);
        rows[3][2] = 0.0;
        assert!(SpeedPolygon::new(rows).unwrap_err().contains("row 3"));
        let mut rows = octagon(1.0);
        rows[5] = [0.0, 0.0, 1.0];
        assert!(SpeedPolygon::new(rows).unwrap_err().contains("zero normal"));
        assert!(SpeedPolygon::new(octagon(1.0)[..2].to_vec()).is_err());
        // A triangle is a polygon.
        let tri = (0..3)
            .map(|k| {
                let t = k as f64 * 2.0 * PI / 3.0;
                [t.cos(), t.sin(), 1.0]
            })
            .collect();
        let t = SpeedPolygon::new(tri).unwrap();
        assert!((t.radius() - 2.0).abs() < 1e-12, "{}", t.radius());
    }
}
