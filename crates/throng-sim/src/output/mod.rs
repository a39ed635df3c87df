//! The files a run writes into its output directory, each whole or not at all
//! ([`crate::atomic`]): `trajectories.csv` always, `trajectories.sqlite` with `--sqlite`,
//! `trajectories.svg` with `--svg`, `viewer.html` and `view.json` with `--html`, and
//! `summary.json` last, once everything else is in place.

pub mod csv;
pub mod geometry;
pub mod html;
pub mod sqlite;
pub mod summary;
pub mod svg;

use crate::agents::AgentRecord;
use crate::Summary;
use geometry::Bounds;
use glam::Vec2;
use std::io;
use std::path::{Path, PathBuf};
use throng_core::{ObstacleKind, World};
use throng_nav::Goal;
use throng_scene::Scene;

/// One agent in a recorded frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameAgent {
    /// The agent's scene id.
    pub id: u32,
    /// Position, m.
    pub position: Vec2,
    /// Velocity, m/s.
    pub velocity: Vec2,
}

/// Receives the recorded states of a run, in step order, each sorted by agent id.
pub trait FrameSink {
    /// State `step` (0 = initial).
    ///
    /// # Errors
    ///
    /// The state could not be written; the run stops with [`crate::RunError::Io`].
    fn frame(&mut self, step: u64, agents: &[FrameAgent]) -> io::Result<()>;
}

/// A sink that records nothing.
impl FrameSink for () {
    fn frame(&mut self, _step: u64, _agents: &[FrameAgent]) -> io::Result<()> {
        Ok(())
    }
}

/// What a stopped run hands to its files: the summary and every agent's record.
#[derive(Clone, Copy, Debug)]
pub struct RunOutcome<'a> {
    /// The numbers of `summary.json`.
    pub summary: &'a Summary,
    /// Every agent that took part, in order of appearance.
    pub agents: &'a [AgentRecord],
}

/// Which optional files to write.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OutputOptions {
    /// Write `trajectories.sqlite`.
    pub sqlite: bool,
    /// Write `trajectories.svg`.
    pub svg: bool,
    /// Write `viewer.html` and `view.json`.
    pub html: bool,
}

/// Every sink of a run, fed the same frames.
#[derive(Debug)]
pub struct Recorder {
    dir: PathBuf,
    csv: csv::CsvSink,
    sqlite: Option<sqlite::SqliteSink>,
    svg: Option<svg::SvgSink>,
    html: Option<html::HtmlSink>,
}

/// The obstacles of a world as (kind, vertices as given).
pub fn obstacle_polygons(world: &World) -> Vec<(ObstacleKind, Vec<Vec2>)> {
    let set = world.obstacles();
    (0..set.len())
        .filter_map(|i| set.polygon(i).map(|(kind, v)| (kind, v.collect())))
        .collect()
}

/// Grows `bounds` to cover `goal`.
pub(crate) fn add_goal(bounds: &mut Bounds, goal: &Goal) {
    match *goal {
        Goal::Point(p) => bounds.add(p),
        Goal::Circle { center, radius } => {
            bounds.add(center - Vec2::splat(radius));
            bounds.add(center + Vec2::splat(radius));
        }
        Goal::Rect { min, max } => {
            bounds.add(min);
            bounds.add(max);
        }
    }
}

/// Everything a scene places: agents' starts and goals and the spawners' regions and goals.
pub fn scene_bounds(scene: &Scene) -> Bounds {
    let mut b = Bounds::EMPTY;
    for a in &scene.agents {
        b.add(a.position - Vec2::splat(a.params.radius));
        b.add(a.position + Vec2::splat(a.params.radius));
        a.plan.goals.iter().for_each(|g| add_goal(&mut b, g));
    }
    for s in &scene.spawners {
        add_goal(&mut b, &s.region);
        s.plan.goals.iter().for_each(|g| add_goal(&mut b, g));
    }
    b
}

impl Recorder {
    /// Starts the files of a run of `scene` in `dir` (which must exist).
    ///
    /// # Errors
    ///
    /// A file cannot be created in `dir`.
    pub fn create(
        dir: &Path,
        scene: &Scene,
        world: &World,
        record_every: u64,
        options: OutputOptions,
    ) -> io::Result<Self> {
        let csv = csv::CsvSink::create(dir)?;
        let sqlite = if options.sqlite {
            Some(sqlite::SqliteSink::create(
                dir,
                scene.simulation.time_step,
                record_every,
            )?)
        } else {
            None
        };
        let svg = options.svg.then(|| {
            let mut extent = scene_bounds(scene);
            for (_, v) in obstacle_polygons(world) {
                v.into_iter().for_each(|p| extent.add(p));
            }
            svg::SvgSink::new(extent)
        });
        Ok(Recorder {
            dir: dir.to_path_buf(),
            csv,
            sqlite,
            svg,
            html: options.html.then(html::HtmlSink::new),
        })
    }

    /// Puts every file in place, `summary.json` last; returns their paths in that order.
    ///
    /// # Errors
    ///
    /// A file cannot be written or renamed into place.
    pub fn finish(
        self,
        scene: &Scene,
        world: &World,
        outcome: &RunOutcome<'_>,
    ) -> io::Result<Vec<PathBuf>> {
        let obstacles = obstacle_polygons(world);
        let mut written = vec![self.csv.commit()?];
        if let Some(db) = self.sqlite {
            written.push(db.commit(&obstacles, scene_bounds(scene))?);
        }
        if let Some(svg) = self.svg {
            written.push(svg.commit(&self.dir, &scene.name, outcome.agents, &obstacles)?);
        }
        if let Some(page) = self.html {
            written.extend(page.commit(&self.dir, scene, world, outcome)?);
        }
        written.push(outcome.summary.write(&self.dir)?);
        Ok(written)
    }
}

impl FrameSink for Recorder {
    fn frame(&mut self, step: u64, agents: &[FrameAgent]) -> io::Result<()> {
        self.csv.frame(step, agents)?;
        if let Some(db) = &mut self.sqlite {
            db.frame(step, agents)?;
        }
        if let Some(svg) = &mut self.svg {
            svg.frame(step, agents)?;
        }
        if let Some(page) = &mut self.html {
            page.frame(step, agents)?;
        }
        Ok(())
    }
}
