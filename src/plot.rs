//! SVG figures of runs, drawn with plotters' SVG backend (no fonts needed:
//! text stays text in the SVG).
//!
//! - [`trajectories`]: one panel per run side by side, on common axes: each
//!   agent's path (one 2-px polyline per agent and panel), hollow start and
//!   filled end markers, obstacles as grey discs where they start, the goal
//!   as a cross; a team in space is drawn from above (x, y);
//! - [`series`]: several time series on one axis with a legend (lambda_2(t)
//!   per law, minimum distance over time);
//! - [`altitudes`]: for teams in space, one panel per run of each agent's
//!   altitude z(t), beside the top view of [`trajectories`].

use plotters::coord::Shift;
use plotters::element::ErrorBar;
use plotters::prelude::*;

use crate::control::Obstacle;
use crate::control::P3;

/// One panel: a title and the sampled positions (steps x n).
pub struct Panel<'a> {
    /// The figure's title.
    pub title: &'a str,
    /// Sample times (s).
    pub t: &'a [f64],
    /// Positions over time: samples x agents.
    pub positions: &'a [Vec<P3>],
}

const PANEL: (u32, u32) = (420, 420);

fn color(i: usize) -> RGBColor {
    let c = Palette99::pick(i).to_rgba();
    RGBColor(c.0, c.1, c.2)
}

/// Common bounds of every panel, obstacle and goal, with a 5 % margin, made square.
fn bounds(panels: &[Panel], obstacles: &[Obstacle], goal: Option<P3>) -> ([f64; 2], [f64; 2]) {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    let mut see = |p: P3, r: f64| {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k] - r);
            hi[k] = hi[k].max(p[k] + r);
        }
    };
    panels
        .iter()
        .flat_map(|p| p.positions.iter().flatten())
        .for_each(|p| see(*p, 0.0));
    obstacles.iter().for_each(|o| see(o.center, o.radius));
    if let Some(g) = goal {
        see(g, 0.0);
    }
    if !lo[0].is_finite() {
        return ([-1.0, 1.0], [-1.0, 1.0]);
    }
    let span = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-6) * 1.1;
    let mid = [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0];
    (
        [mid[0] - span / 2.0, mid[0] + span / 2.0],
        [mid[1] - span / 2.0, mid[1] + span / 2.0],
    )
}

fn draw_panel<'a>(
    area: &DrawingArea<SVGBackend<'a>, Shift>,
    panel: &Panel,
    obstacles: &[Obstacle],
    goal: Option<P3>,
    (xr, yr): ([f64; 2], [f64; 2]),
) -> Result<(), Box<dyn std::error::Error + 'a>> {
    let mut chart = ChartBuilder::on(area)
        .caption(panel.title, ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(32)
        .y_label_area_size(40)
        .build_cartesian_2d(xr[0]..xr[1], yr[0]..yr[1])?;
    chart
        .configure_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .light_line_style(WHITE)
        .draw()?;
    for o in obstacles {
        let ring: Vec<(f64, f64)> = (0..64)
            .map(|k| {
                let a = k as f64 / 64.0 * std::f64::consts::TAU;
                (
                    o.center[0] + o.radius * a.cos(),
                    o.center[1] + o.radius * a.sin(),
                )
            })
            .collect();
        chart.draw_series(std::iter::once(Polygon::new(
            ring,
            RGBColor(190, 190, 190).filled(),
        )))?;
    }
    if let Some(g) = goal {
        chart.draw_series(std::iter::once(Cross::new(
            (g[0], g[1]),
            6,
            BLACK.stroke_width(2),
        )))?;
    }
    let n = panel.positions.first().map_or(0, Vec::len);
    for i in 0..n {
        let c = color(i);
        let path: Vec<(f64, f64)> = panel.positions.iter().map(|x| (x[i][0], x[i][1])).collect();
        chart.draw_series(LineSeries::new(path.iter().copied(), c.stroke_width(2)))?;
        if let (Some(s), Some(e)) = (path.first(), path.last()) {
            chart.draw_series([
                Circle::new(*s, 4, c.stroke_width(1)),
                Circle::new(*e, 4, c.filled()),
            ])?;
        }
    }
    Ok(())
}

/// Side-by-side trajectory panels (module docs). Hollow circles mark
/// starts, filled ones the ends.
pub fn trajectories(panels: &[Panel], obstacles: &[Obstacle], goal: Option<P3>) -> String {
    let mut svg = String::new();
    let k = panels.len().max(1) as u32;
    {
        let root = SVGBackend::with_string(&mut svg, (PANEL.0 * k, PANEL.1)).into_drawing_area();
        let _ = root.fill(&WHITE);
        let b = bounds(panels, obstacles, goal);
        for (area, panel) in root.split_evenly((1, k as usize)).iter().zip(panels) {
            // Drawing into an in-memory string cannot fail for I/O reasons;
            // a panel that fails to lay out is left blank rather than aborting.
            let _ = draw_panel(area, panel, obstacles, goal, b);
        }
        let _ = root.present();
    }
    svg
}

/// Each agent's altitude over time, one panel per run side by side on
/// common axes (the companion of a 3-D team's top view).
pub fn altitudes(panels: &[Panel]) -> String {
    let mut svg = String::new();
    let k = panels.len().max(1) as u32;
    {
        let root = SVGBackend::with_string(&mut svg, (PANEL.0 * k, 300)).into_drawing_area();
        let _ = root.fill(&WHITE);
        let zs = panels
            .iter()
            .flat_map(|p| p.positions.iter().flatten().map(|q| q[2]));
        let (lo, hi) = zs.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), z| {
            (a.min(z), b.max(z))
        });
        let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) };
        let pad = ((hi - lo) * 0.05).max(1e-3);
        let t1 = panels
            .iter()
            .flat_map(|p| p.t.last().copied())
            .fold(1e-9, f64::max);
        for (area, panel) in root.split_evenly((1, k as usize)).iter().zip(panels) {
            let _ = draw_altitude(area, panel, t1, (lo - pad, hi + pad));
        }
        let _ = root.present();
    }
    svg
}

fn draw_altitude<'a>(
    area: &DrawingArea<SVGBackend<'a>, Shift>,
    panel: &Panel,
    t1: f64,
    (z0, z1): (f64, f64),
) -> Result<(), Box<dyn std::error::Error + 'a>> {
    let mut chart = ChartBuilder::on(area)
        .caption(panel.title, ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(32)
        .y_label_area_size(40)
        .build_cartesian_2d(0.0..t1, z0..z1)?;
    chart
        .configure_mesh()
        .x_desc("t (s)")
        .y_desc("z (m)")
        .light_line_style(WHITE)
        .draw()?;
    let n = panel.positions.first().map_or(0, Vec::len);
    for i in 0..n {
        let line = panel
            .t
            .iter()
            .zip(panel.positions)
            .map(|(&t, x)| (t, x[i][2]));
        chart.draw_series(LineSeries::new(line, color(i).stroke_width(2)))?;
    }
    Ok(())
}

type Drawn<'a> = Result<(), Box<dyn std::error::Error + 'a>>;

/// A 640 x 400 figure drawn by `draw` into an SVG string. Drawing into
/// memory cannot fail for I/O reasons; a figure that fails to lay out is
/// left blank rather than aborting the answer.
fn figure(draw: impl for<'a> FnOnce(&DrawingArea<SVGBackend<'a>, Shift>) -> Drawn<'a>) -> String {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (640, 400)).into_drawing_area();
        let _ = root.fill(&WHITE);
        let _ = draw(&root);
        let _ = root.present();
    }
    svg
}

/// Named time series (t, value) on one axis, with a legend.
pub fn series(title: &str, y_desc: &str, lines: &[(String, Vec<(f64, f64)>)]) -> String {
    figure(|root| draw_series(root, title, y_desc, lines))
}

fn draw_series<'a>(
    root: &DrawingArea<SVGBackend<'a>, Shift>,
    title: &str,
    y_desc: &str,
    lines: &[(String, Vec<(f64, f64)>)],
) -> Result<(), Box<dyn std::error::Error + 'a>> {
    let pts = lines
        .iter()
        .flat_map(|l| l.1.iter())
        .filter(|p| p.0.is_finite() && p.1.is_finite());
    let (mut t1, mut y0, mut y1) = (0.0_f64, f64::INFINITY, f64::NEG_INFINITY);
    for &(t, y) in pts {
        t1 = t1.max(t);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if !y0.is_finite() {
        (y0, y1) = (0.0, 1.0);
    }
    let pad = ((y1 - y0) * 0.05).max(1e-9);
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(56)
        .build_cartesian_2d(0.0..t1.max(1e-9), (y0 - pad)..(y1 + pad))?;
    chart
        .configure_mesh()
        .x_desc("t (s)")
        .y_desc(y_desc)
        .draw()?;
    for (k, (name, line)) in lines.iter().enumerate() {
        let c = color(k);
        chart
            .draw_series(LineSeries::new(
                line.iter().copied().filter(|p| p.1.is_finite()),
                c.stroke_width(2),
            ))?
            .label(name.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .position(SeriesLabelPosition::UpperRight)
        .draw()?;
    Ok(())
}

/// One bar per group (its mean) with an error bar of one standard deviation
/// and the group's minimum and maximum as points: a metric of a sweep per law.
pub fn spread(title: &str, y_desc: &str, groups: &[(String, Vec<f64>)]) -> String {
    figure(|root| draw_spread(root, title, y_desc, groups))
}

fn draw_spread<'a>(
    root: &DrawingArea<SVGBackend<'a>, Shift>,
    title: &str,
    y_desc: &str,
    groups: &[(String, Vec<f64>)],
) -> Result<(), Box<dyn std::error::Error + 'a>> {
    let stats: Vec<(f64, f64, f64, f64)> = groups
        .iter()
        .map(|(_, v)| {
            let n = v.len().max(1) as f64;
            let mean = v.iter().sum::<f64>() / n;
            let sd = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt();
            let (lo, hi) = v
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                    (a.min(x), b.max(x))
                });
            (mean, sd, lo, hi)
        })
        .collect();
    let (mut y0, mut y1) = stats
        .iter()
        .fold((0.0_f64, f64::NEG_INFINITY), |(a, b), s| {
            (a.min(s.2).min(s.0 - s.1), b.max(s.3).max(s.0 + s.1))
        });
    if !y1.is_finite() || y1 <= y0 {
        (y0, y1) = (0.0, 1.0);
    }
    let pad = (y1 - y0) * 0.05;
    let k = groups.len().max(1) as f64;
    let mut chart = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 18))
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(56)
        .build_cartesian_2d(-0.5..k - 0.5, (y0 - pad)..(y1 + pad))?;
    let names: Vec<String> = groups.iter().map(|g| g.0.clone()).collect();
    chart
        .configure_mesh()
        .x_labels(groups.len().max(1))
        .x_label_formatter(&|x| {
            let i = x.round();
            if (x - i).abs() < 1e-6 && i >= 0.0 {
                names.get(i as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        })
        .y_desc(y_desc)
        .draw()?;
    for (i, &(mean, sd, lo, hi)) in stats.iter().enumerate() {
        let x = i as f64;
        let c = color(i);
        chart.draw_series(std::iter::once(Rectangle::new(
            [(x - 0.3, 0.0_f64.max(y0)), (x + 0.3, mean)],
            c.mix(0.5).filled(),
        )))?;
        chart.draw_series(std::iter::once(ErrorBar::new_vertical(
            x,
            mean - sd,
            mean,
            mean + sd,
            BLACK.stroke_width(2),
            12,
        )))?;
        chart.draw_series([
            Circle::new((x, lo), 3, BLACK.filled()),
            Circle::new((x, hi), 3, BLACK.filled()),
        ])?;
    }
    Ok(())
}
