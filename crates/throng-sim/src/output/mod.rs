//! The files a run writes into its output directory: `trajectories.csv` always,
//! `trajectories.sqlite` with `--sqlite`, `trajectories.svg` with `--svg`, `viewer.html` and
//! `view.json` with `--html`, and `summary.json` last.
//!
//! They are published as one set ([`publish`]): written into a fresh staging folder beside
//! the output folder and swapped in for it once the run has stopped, so that a folder never
//! holds files from two runs, and a run that fails or is cancelled leaves the folder as it
//! was. [`estimate`] says beforehand how much a run will write.

pub mod csv;
pub mod estimate;
pub mod geometry;
pub mod html;
pub mod publish;
pub mod sqlite;
pub mod summary;
pub mod svg;

use crate::agents::AgentRecord;
use crate::Summary;
use geometry::Bounds;
use glam::Vec2;
use publish::{OutputError, Staging};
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

/// Every sink of a run, fed the same frames, writing into the run's staging folder.
#[derive(Debug)]
pub struct Recorder {
    csv: csv::CsvSink,
    sqlite: Option<sqlite::SqliteSink>,
    svg: Option<svg::SvgSink>,
    html: Option<html::HtmlSink>,
    /// Last, so that it is dropped after the sinks have closed their files.
    staging: Staging,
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
    /// Starts the files of a run of `scene` that will be published into `dest` (see
    /// [`publish`]: the folder and its parents are created if missing).
    ///
    /// # Errors
    ///
    /// The folder cannot be used ([`OutputError`]), or a file cannot be created.
    pub fn create(
        dest: &Path,
        scene: &Scene,
        world: &World,
        record_every: u64,
        options: OutputOptions,
    ) -> Result<Self, OutputError> {
        let staging = Staging::create(dest)?;
        let create = |source| OutputError::Create {
            dir: dest.to_path_buf(),
            source,
        };
        let dir = staging.path();
        let csv = csv::CsvSink::create(dir).map_err(create)?;
        let sqlite = if options.sqlite {
            Some(
                sqlite::SqliteSink::create(dir, scene.simulation.time_step, record_every)
                    .map_err(create)?,
            )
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
            csv,
            sqlite,
            svg,
            html: options.html.then(html::HtmlSink::new),
            staging,
        })
    }

    /// Completes every file in the staging folder, `summary.json` last, and publishes them
    /// as one set; returns their paths in the output folder, in that order.
    ///
    /// # Errors
    ///
    /// A file cannot be written, or the set cannot be published; the output folder is then
    /// as it was.
    pub fn finish(
        self,
        scene: &Scene,
        world: &World,
        outcome: &RunOutcome<'_>,
    ) -> io::Result<Vec<PathBuf>> {
        let Recorder {
            csv,
            sqlite,
            svg,
            html,
            staging,
        } = self;
        let dir = staging.path().to_path_buf();
        let obstacles = obstacle_polygons(world);
        let mut written = vec![csv.commit()?];
        if let Some(db) = sqlite {
            written.push(db.commit(&obstacles, scene_bounds(scene))?);
        }
        if let Some(svg) = svg {
            written.push(svg.commit(&dir, &scene.name, outcome.agents, &obstacles)?);
        }
        if let Some(page) = html {
            written.extend(page.commit(&dir, scene, world, outcome)?);
        }
        written.push(outcome.summary.write(&dir)?);
        let dest = staging.publish().map_err(io::Error::other)?;
        Ok(written
            .iter()
            .filter_map(|p| p.file_name().map(|n| dest.join(n)))
            .collect())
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
