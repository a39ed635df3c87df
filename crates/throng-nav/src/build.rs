//! Guidance builds as values: what one build needs ([`Work`], owned, so that it can run on
//! another thread), what it makes ([`Built`]), and builds running on worker threads
//! ([`Pending`]), swapped in at a fixed update so that results never depend on timing.

use crate::flow_field::{FlowField, FlowGeometry, FlowGrid};
use crate::goal::Goal;
use crate::roadmap::{Roadmap, RoadmapField};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use throng_core::glam::Vec2;
use throng_core::ObstacleSet;

/// One build, with everything it needs but the obstacles.
#[derive(Clone, Debug)]
pub(crate) enum Work {
    /// The roadmap of radius `radius` (m), nodes `margin` (m) farther out.
    Roadmap { radius: f32, margin: f32 },
    /// The shortest paths to `target` (m) over `map`.
    RoadmapField { map: Arc<Roadmap>, target: Vec2 },
    /// The flow grid of `geometry`.
    FlowGrid { geometry: FlowGeometry },
    /// The flow field to `goal` over `grid`.
    FlowField { grid: Arc<FlowGrid>, goal: Goal },
}

/// What a build makes.
#[derive(Debug)]
pub(crate) enum Built {
    Roadmap(Roadmap),
    RoadmapField(RoadmapField),
    FlowGrid(FlowGrid),
    FlowField(FlowField),
}

impl Work {
    /// Runs the build against `obstacles`.
    pub fn run(&self, obstacles: &ObstacleSet) -> Built {
        match self {
            Work::Roadmap { radius, margin } => {
                Built::Roadmap(Roadmap::build(obstacles, *radius, *margin))
            }
            Work::RoadmapField { map, target } => {
                Built::RoadmapField(map.field(obstacles, *target))
            }
            Work::FlowGrid { geometry } => {
                Built::FlowGrid(FlowGrid::with_geometry(obstacles, *geometry))
            }
            Work::FlowField { grid, goal } => Built::FlowField(FlowField::new(grid, goal)),
        }
    }
}

/// A build running on a worker thread, for radius class `class`, to be swapped in at the
/// navigator update `due` (waiting for it then if it is not done).
#[derive(Clone, Debug)]
pub(crate) struct Pending {
    pub class: u32,
    pub work: Work,
    pub due: u64,
    /// The goal key of a field build (`None` for a roadmap or a grid).
    pub key: Option<[u32; 5]>,
    /// The obstacles it builds against.
    obstacles: Arc<ObstacleSet>,
    /// The worker, until someone takes its result (a navigator's clone shares it).
    worker: Arc<Mutex<Option<JoinHandle<Built>>>>,
}

impl Pending {
    /// Starts `work` on a thread of its own (not the rayon pool, which the caller may be
    /// blocking), over a shared copy of the obstacles.
    pub fn start(
        class: u32,
        key: Option<[u32; 5]>,
        work: Work,
        due: u64,
        obstacles: &Arc<ObstacleSet>,
    ) -> Self {
        let (job, shared) = (work.clone(), obstacles.clone());
        let worker = std::thread::Builder::new()
            .name("throng-guidance".into())
            .spawn(move || job.run(&shared))
            .ok();
        Self::with_worker(class, key, work, due, obstacles, worker)
    }

    fn with_worker(
        class: u32,
        key: Option<[u32; 5]>,
        work: Work,
        due: u64,
        obstacles: &Arc<ObstacleSet>,
        worker: Option<JoinHandle<Built>>,
    ) -> Self {
        Pending {
            class,
            work,
            due,
            key,
            obstacles: obstacles.clone(),
            worker: Arc::new(Mutex::new(worker)),
        }
    }

    #[cfg(feature = "serde")]
    /// A build still to be swapped in at `due` whose result will be made when it is
    /// (restored from a snapshot: the result is the same whenever it is made).
    pub fn deferred(
        class: u32,
        key: Option<[u32; 5]>,
        work: Work,
        due: u64,
        obstacles: &Arc<ObstacleSet>,
    ) -> Self {
        Self::with_worker(class, key, work, due, obstacles, None)
    }

    /// The result, waiting for the worker if it is not done. Built here instead if there
    /// is no worker (none could be started, a clone of the navigator took its result, or
    /// the build was restored from a snapshot): the result is the same.
    pub fn finish(self) -> Built {
        let worker = self.worker.lock().ok().and_then(|mut w| w.take());
        match worker.map(JoinHandle::join) {
            Some(Ok(built)) => built,
            _ => self.work.run(&self.obstacles),
        }
    }
}
