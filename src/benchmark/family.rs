//! The benchmark's scenario families: where a team of n starts, where each
//! agent must go, and what stands in the way, drawn from a seed.
//!
//! Every family is laid out for agents `spacing` apart at the start and at
//! the goals (the caller's spacing: a multiple of the safety distance), so
//! the same family scales from 8 to 1024 agents at the same density. The
//! draw is ChaCha8 seeded by (family, n, seed) alone.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::control::P3;

/// A scenario family and its parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Family {
    /// Agents on a circle (`dim` 2) or a sphere (`dim` 3) swap to their
    /// antipodes; the seed turns the layout and jitters each agent by up
    /// to a tenth of the spacing (an exact circle is one seed's worth of
    /// symmetry).
    Antipodal {
        /// 2 (circle) or 3 (sphere).
        dim: usize,
    },
    /// Two square blocks cross at right angles: one flows +x, the other +y,
    /// through the same square; lattice starts jittered by the seed.
    Crossing,
    /// Random starts and random goals in a square strewn with disc
    /// obstacles covering `density` of its area (0 <= density <= 0.3).
    ObstacleField {
        /// Fraction of the square the obstacles cover.
        density: f64,
    },
    /// Two blocks swap ends through a straight corridor four agents wide
    /// (walls of overlapping discs): two-way traffic in a narrow passage.
    Corridor,
    /// One block passes a wall through a doorway three agents wide.
    Doorway,
    /// A connected block whose goals pull its two halves apart: the
    /// filter keeps lambda_2 above its bound while the goals cannot all be
    /// reached (reach is not the point; connectivity kept is).
    Connectivity,
}

impl Family {
    /// Every family the benchmark runs, with its default parameter.
    pub const ALL: [Family; 7] = [
        Family::Antipodal { dim: 2 },
        Family::Antipodal { dim: 3 },
        Family::Crossing,
        Family::ObstacleField { density: 0.1 },
        Family::Corridor,
        Family::Doorway,
        Family::Connectivity,
    ];

    /// The family's name in tables and on the command line.
    pub fn name(&self) -> String {
        match self {
            Self::Antipodal { dim: 3 } => "antipodal_sphere".into(),
            Self::Antipodal { .. } => "antipodal_circle".into(),
            Self::Crossing => "crossing".into(),
            Self::ObstacleField { density } => format!("obstacle_field_{density}"),
            Self::Corridor => "corridor".into(),
            Self::Doorway => "doorway".into(),
            Self::Connectivity => "connectivity".into(),
        }
    }

    /// The family a name names (`obstacle_field_D` with its density).
    pub fn parse(s: &str) -> Option<Self> {
        let f = match s {
            "antipodal_circle" => Self::Antipodal { dim: 2 },
            "antipodal_sphere" => Self::Antipodal { dim: 3 },
            "crossing" => Self::Crossing,
            "obstacle_field" => Self::ObstacleField { density: 0.1 },
            "corridor" => Self::Corridor,
            "doorway" => Self::Doorway,
            "connectivity" => Self::Connectivity,
            other => {
                let d: f64 = other.strip_prefix("obstacle_field_")?.parse().ok()?;
                if !(0.0..=0.3).contains(&d) {
                    return None;
                }
                Self::ObstacleField { density: d }
            }
        };
        Some(f)
    }

    /// The team's dimension.
    pub fn dim(&self) -> usize {
        match self {
            Self::Antipodal { dim } => *dim,
            _ => 2,
        }
    }

    /// Whether the family has a passage that agents file through (its
    /// horizon grows with the team).
    pub fn queues(&self) -> bool {
        matches!(self, Self::Corridor | Self::Doorway)
    }
}

/// A disc obstacle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Disc {
    /// Centre (m).
    pub center: P3,
    /// Radius (m).
    pub radius: f64,
}

/// One seed's layout.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// Start positions.
    pub starts: Vec<P3>,
    /// One goal per agent.
    pub goals: Vec<P3>,
    /// Obstacles.
    pub obstacles: Vec<Disc>,
    /// The width of the narrowest passage (m), for families that have one.
    pub passage: Option<f64>,
}

impl Layout {
    /// Starts and goals in open space.
    fn open(starts: Vec<P3>, goals: Vec<P3>) -> Self {
        Self {
            starts,
            goals,
            obstacles: Vec::new(),
            passage: None,
        }
    }

    /// The longest straight start-to-goal distance (m).
    pub fn longest_path(&self) -> f64 {
        self.starts
            .iter()
            .zip(&self.goals)
            .map(|(a, b)| dist(*a, *b))
            .fold(0.0, f64::max)
    }
}

fn dist(a: P3, b: P3) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// The seed of one (family, n, seed) draw: FNV-1a over the family's name,
/// then n and the seed, so families and sizes never share a stream.
fn rng(family: &Family, n: usize, seed: u64) -> ChaCha8Rng {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in family
        .name()
        .bytes()
        .chain((n as u64).to_le_bytes())
        .chain(seed.to_le_bytes())
    {
        h = (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3);
    }
    ChaCha8Rng::seed_from_u64(h)
}

/// A `rows` x `cols` lattice of `n` points `pitch` apart, lower-left corner
/// at `origin`, row by row.
fn block(n: usize, pitch: f64, origin: [f64; 2]) -> Vec<P3> {
    wide_block(n, pitch, origin, 1.0)
}

/// [`block`] with about `aspect` times as many columns as rows.
fn wide_block(n: usize, pitch: f64, origin: [f64; 2], aspect: f64) -> Vec<P3> {
    let cols = ((n as f64 * aspect).sqrt().ceil() as usize).clamp(1, n.max(1));
    (0..n)
        .map(|k| {
            let (r, c) = (k / cols, k % cols);
            [
                origin[0] + c as f64 * pitch,
                origin[1] + r as f64 * pitch,
                0.0,
            ]
        })
        .collect()
}

/// The side of the square [`block`] fills.
fn block_side(n: usize, pitch: f64) -> f64 {
    ((n as f64).sqrt().ceil() - 1.0).max(0.0) * pitch
}

/// Each point moved by up to `amount` on every planar axis.
fn jitter(points: &mut [P3], amount: f64, rng: &mut ChaCha8Rng) {
    for p in points {
        p[0] += rng.random_range(-amount..=amount);
        p[1] += rng.random_range(-amount..=amount);
    }
}

/// A wall of overlapping discs of radius `r` from `a` to `b` (planar).
fn wall(a: [f64; 2], b: [f64; 2], r: f64) -> Vec<Disc> {
    let len = (b[0] - a[0]).hypot(b[1] - a[1]);
    let k = (len / r).ceil().max(1.0) as usize;
    (0..=k)
        .map(|i| {
            let s = i as f64 / k as f64;
            Disc {
                center: [a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]), 0.0],
                radius: r,
            }
        })
        .collect()
}

/// The layout whose goals are the starts mirrored in x = 0, through a
/// passage `passage` wide.
fn mirrored(starts: Vec<P3>, obstacles: Vec<Disc>, passage: f64) -> Layout {
    let goals = starts.iter().map(|p| [-p[0], p[1], 0.0]).collect();
    Layout {
        starts,
        goals,
        obstacles,
        passage: Some(passage),
    }
}

/// A wall along x = `x` with an opening between y = -`y0` and `y0` (the
/// first discs' centres), reaching `reach` beyond it on each side.
fn door_wall(x: f64, y0: f64, reach: f64, r: f64) -> Vec<Disc> {
    let mut discs = wall([x, y0], [x, y0 + reach], r);
    discs.extend(wall([x, -y0], [x, -y0 - reach], r));
    discs
}

/// The layout of `family` for `n` agents `spacing` apart (agents `width`
/// across), drawn from `seed`. `None` when the random field cannot place
/// its agents (a density the square cannot hold).
pub fn layout(family: &Family, n: usize, spacing: f64, width: f64, seed: u64) -> Option<Layout> {
    let mut rng = rng(family, n, seed);
    let s = spacing;
    let lay = match *family {
        Family::Antipodal { dim } => {
            let starts = if dim == 3 {
                sphere(n, s, &mut rng)
            } else {
                circle(n, s, &mut rng)
            };
            let goals = starts.iter().map(|p| p.map(|c| -c)).collect();
            Layout::open(starts, goals)
        }
        Family::Crossing => {
            // Pitch 1.6 s with jitter 0.2 s keeps the draw s apart:
            // 1.6 s - 2 sqrt(2) 0.2 s > s.
            let (a, b) = (n / 2, n - n / 2);
            let pitch = 1.6 * s;
            let side = block_side(b.max(a), pitch);
            let gap = side / 2.0 + 2.0 * s;
            // Block A left of the crossing square, flowing +x; block B below
            // it, flowing +y; each ends as far past the square.
            let mut starts = block(a, pitch, [-side - gap - side / 2.0, -side / 2.0]);
            starts.extend(block(b, pitch, [-side / 2.0, -side - gap - side / 2.0]));
            jitter(&mut starts, 0.2 * s, &mut rng);
            let travel = 2.0 * (side + gap);
            let goals = starts
                .iter()
                .enumerate()
                .map(|(i, p)| {
                    if i < a {
                        [p[0] + travel, p[1], 0.0]
                    } else {
                        [p[0], p[1] + travel, 0.0]
                    }
                })
                .collect();
            Layout::open(starts, goals)
        }
        Family::ObstacleField { density } => field(n, s, width, density, &mut rng)?,
        Family::Corridor => {
            let pitch = 1.6 * s;
            let w = 4.0 * s;
            let half = n / 2;
            let side = block_side(half.max(n - half), pitch);
            let (len, r) = (6.0 * s + side, width / 2.0);
            // Walls at y = +-(w/2 + r), from x = -len/2 to len/2, and a
            // wall across each end with the corridor's mouth in it, long
            // enough that going round is the longer way.
            let y = w / 2.0 + r;
            let reach = side + 8.0 * s;
            let mut obstacles = door_wall(-len / 2.0, y, reach, r);
            obstacles.extend(door_wall(len / 2.0, y, reach, r));
            obstacles.extend(wall([-len / 2.0, y], [len / 2.0, y], r));
            obstacles.extend(wall([-len / 2.0, -y], [len / 2.0, -y], r));
            let start_x = len / 2.0 + 2.0 * s;
            let mut starts = block(half, pitch, [-start_x - side, -side / 2.0]);
            starts.extend(block(n - half, pitch, [start_x, -side / 2.0]));
            jitter(&mut starts, 0.2 * s, &mut rng);
            // Each block ends where the other started.
            mirrored(starts, obstacles, w)
        }
        Family::Doorway => {
            let pitch = 1.6 * s;
            let door = 3.0 * s;
            let side = block_side(n, pitch);
            let r = width / 2.0;
            let reach = side + 8.0 * s;
            // A wall along x = 0 with the door centred at y = 0, long
            // enough that going round is the longer way.
            let obstacles = door_wall(0.0, door / 2.0 + r, reach, r);
            let mut starts = block(n, pitch, [-3.0 * s - side, -side / 2.0]);
            jitter(&mut starts, 0.2 * s, &mut rng);
            mirrored(starts, obstacles, door)
        }
        Family::Connectivity => {
            // Twice as long as it is tall, so lambda_2 is the mode along
            // the pull and well apart from the next: in a square block the
            // two axes' modes are nearly equal, and a filter that follows
            // one Fiedler vector lets the other fall (measured at n = 16,
            // seed 0, single integrators: lambda_2 down to 49 % of its
            // bound in a square block, to 92 % in this one).
            let pitch = 1.2 * s;
            let mut starts = wide_block(n, pitch, [0.0, 0.0], 2.0);
            let (wide, tall) = starts
                .iter()
                .fold((0.0f64, 0.0f64), |(w, h), p| (w.max(p[0]), h.max(p[1])));
            for p in &mut starts {
                p[0] -= wide / 2.0;
                p[1] -= tall / 2.0;
            }
            jitter(&mut starts, 0.05 * s, &mut rng);
            // The left half of the block is pulled left, the right half
            // right, each by three block lengths (and at least 10 s).
            let pull = (3.0 * wide).max(10.0 * s);
            let goals = starts
                .iter()
                .map(|p| {
                    let dir = if p[0] < 0.0 { -1.0 } else { 1.0 };
                    [p[0] + dir * pull, p[1], 0.0]
                })
                .collect();
            Layout::open(starts, goals)
        }
    };
    Some(lay)
}

/// n points on a circle whose neighbours are at least 1.25 s apart before
/// the jitter (radius at least 1 m), turned by the seed.
fn circle(n: usize, s: f64, rng: &mut ChaCha8Rng) -> Vec<P3> {
    let r = (1.25 * s * n as f64 / (2.0 * std::f64::consts::PI)).max(1.0);
    let turn = rng.random_range(0.0..std::f64::consts::TAU);
    let mut pts: Vec<P3> = (0..n)
        .map(|k| {
            let a = turn + std::f64::consts::TAU * k as f64 / n as f64;
            [r * a.cos(), r * a.sin(), 0.0]
        })
        .collect();
    jitter(&mut pts, 0.05 * s, rng);
    pts
}

/// n points on a sphere (the Fibonacci lattice, whose nearest neighbours
/// are about 3.1 R / sqrt(n) apart), radius so that they are at least
/// 1.25 s apart (and at least 1 m), under a random rotation.
fn sphere(n: usize, s: f64, rng: &mut ChaCha8Rng) -> Vec<P3> {
    let r = (1.25 * s * (n as f64).sqrt() / 3.0).max(1.0);
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    // A uniform rotation from a uniform unit quaternion (Shoemake 1992).
    let (u1, u2, u3): (f64, f64, f64) = (rng.random(), rng.random(), rng.random());
    let tau = std::f64::consts::TAU;
    let q = [
        (1.0 - u1).sqrt() * (tau * u2).sin(),
        (1.0 - u1).sqrt() * (tau * u2).cos(),
        u1.sqrt() * (tau * u3).sin(),
        u1.sqrt() * (tau * u3).cos(),
    ];
    let rotate = |v: P3| -> P3 {
        let [x, y, z, w] = q;
        let m = [
            [
                1.0 - 2.0 * (y * y + z * z),
                2.0 * (x * y - z * w),
                2.0 * (x * z + y * w),
            ],
            [
                2.0 * (x * y + z * w),
                1.0 - 2.0 * (x * x + z * z),
                2.0 * (y * z - x * w),
            ],
            [
                2.0 * (x * z - y * w),
                2.0 * (y * z + x * w),
                1.0 - 2.0 * (x * x + y * y),
            ],
        ];
        std::array::from_fn(|i| m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2])
    };
    (0..n)
        .map(|k| {
            let z = 1.0 - 2.0 * (k as f64 + 0.5) / n as f64;
            let rho = (1.0 - z * z).sqrt();
            let a = golden * k as f64;
            rotate([r * rho * a.cos(), r * rho * a.sin(), r * z])
        })
        .collect()
}

/// Random starts and goals in a square four agent-areas per agent wide,
/// with disc obstacles of radius 2 `width` covering `density` of it; every
/// start and goal `s` from every other and `s / 2` clear of every obstacle.
fn field(n: usize, s: f64, width: f64, density: f64, rng: &mut ChaCha8Rng) -> Option<Layout> {
    let side = (4.0 * n as f64).sqrt() * s * (1.0 + density).sqrt();
    let r = 2.0 * width;
    let count = (density * side * side / (std::f64::consts::PI * r * r)).round() as usize;
    let obstacles: Vec<Disc> = (0..count)
        .map(|_| Disc {
            center: [
                rng.random_range(0.0..side),
                rng.random_range(0.0..side),
                0.0,
            ],
            radius: r,
        })
        .collect();
    let clear = |p: P3, taken: &[P3]| {
        obstacles
            .iter()
            .all(|o| dist(p, o.center) >= o.radius + s / 2.0)
            && taken.iter().all(|q| dist(p, *q) >= s)
    };
    let mut draw = |taken: &[P3]| -> Option<P3> {
        (0..1000).find_map(|_| {
            let p = [
                rng.random_range(0.0..side),
                rng.random_range(0.0..side),
                0.0,
            ];
            clear(p, taken).then_some(p)
        })
    };
    let mut starts = Vec::with_capacity(n);
    for _ in 0..n {
        let p = draw(&starts)?;
        starts.push(p);
    }
    let mut goals = Vec::with_capacity(n);
    for _ in 0..n {
        let p = draw(&goals)?;
        goals.push(p);
    }
    Some(Layout {
        starts,
        goals,
        obstacles,
        passage: None,
    })
}
