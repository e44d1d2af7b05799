//! The wire names of a filter's warm start (the rows active at the last
//! answer, carried in a step's `state.filter`): `pair:0:1`, `obstacle:3:0`,
//! `workspace:2:5` (wall 2k is axis k's minimum), `keep_edge:0:4`,
//! `lambda2`, `speed:7`, `actuator:1:wheel`, with `#k` for the k-th row of
//! a label that names several (a box limit is four `speed` rows).

use crate::optimize::barrier_qp::Key;
use crate::optimize::rows::{Limit, Row};

const LIMITS: [(Limit, &str); 4] = [
    (Limit::LinearSpeed, "linear_speed"),
    (Limit::AngularSpeed, "angular_speed"),
    (Limit::Wheel, "wheel"),
    (Limit::Acceleration, "acceleration"),
];

/// A key's wire name.
pub fn name(&(row, k): &Key<Row>) -> String {
    let base = match row {
        Row::Pair(i, j) => format!("pair:{i}:{j}"),
        Row::Obstacle { agent, obstacle } => format!("obstacle:{agent}:{obstacle}"),
        Row::Workspace { agent, wall } => format!("workspace:{agent}:{wall}"),
        Row::KeepEdge(i, j) => format!("keep_edge:{i}:{j}"),
        Row::Lambda2 => "lambda2".to_string(),
        Row::Speed(i) => format!("speed:{i}"),
        Row::Actuator { agent, limit } => {
            let name = LIMITS.iter().find(|l| l.0 == limit).map_or("", |l| l.1);
            format!("actuator:{agent}:{name}")
        }
    };
    if k == 0 {
        base
    } else {
        format!("{base}#{k}")
    }
}

/// The key a wire name names, if it names one.
pub fn parse(s: &str) -> Option<Key<Row>> {
    let (base, k) = match s.split_once('#') {
        Some((b, k)) => (b, k.parse().ok()?),
        None => (s, 0),
    };
    let parts: Vec<&str> = base.split(':').collect();
    let n = |i: usize| parts.get(i)?.parse::<usize>().ok();
    let row = match (parts[0], parts.len()) {
        ("pair", 3) => Row::Pair(n(1)?, n(2)?),
        ("obstacle", 3) => Row::Obstacle {
            agent: n(1)?,
            obstacle: n(2)?,
        },
        ("workspace", 3) => Row::Workspace {
            agent: n(1)?,
            wall: n(2)?,
        },
        ("keep_edge", 3) => Row::KeepEdge(n(1)?, n(2)?),
        ("lambda2", 1) => Row::Lambda2,
        ("speed", 2) => Row::Speed(n(1)?),
        ("actuator", 3) => Row::Actuator {
            agent: n(1)?,
            limit: LIMITS.iter().find(|l| l.1 == parts[2])?.0,
        },
        _ => return None,
    };
    Some((row, k))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_name_reads_back_as_its_key_and_nothing_else_reads() {
        let rows = [
            Row::Pair(0, 1),
            Row::Obstacle {
                agent: 3,
                obstacle: 2,
            },
            Row::Workspace { agent: 4, wall: 5 },
            Row::KeepEdge(7, 9),
            Row::Lambda2,
            Row::Speed(11),
            Row::Actuator {
                agent: 2,
                limit: Limit::Wheel,
            },
            Row::Actuator {
                agent: 2,
                limit: Limit::AngularSpeed,
            },
        ];
        for row in rows {
            for k in [0, 3] {
                assert_eq!(parse(&name(&(row, k))), Some((row, k)), "{row:?}");
            }
        }
        assert_eq!(name(&(Row::Speed(3), 2)), "speed:3#2");
        for bad in [
            "",
            "pair:1",
            "pair:a:b",
            "speed:1:2",
            "actuator:1:rocket",
            "lambda2:0",
            "speed:1#x",
            "wall:1:2",
        ] {
            assert_eq!(parse(bad), None, "{bad}");
        }
    }
}
