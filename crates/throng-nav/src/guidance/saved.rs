//! What a snapshot keeps of the guidance, and the guidance rebuilt from it.

use super::*;

/// What a snapshot keeps of the guidance: which roadmaps, grids and fields were built
/// (and when each field was last used), not the caches themselves, which are rebuilt bit
/// for bit from the obstacles.
#[derive(serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct GuidanceData {
    epoch: u64,
    tick: u64,
    goal_bounds: Option<(Vec2, Vec2)>,
    peak_bytes: usize,
    /// Per radius class: the roadmap's radius (m), and its fields.
    roadmaps: Vec<(u32, f32, FieldUses)>,
    /// Per radius class: the flow grid, and its fields.
    flows: Vec<(u32, crate::flow_field::FlowGeometry, FieldUses)>,
    /// Builds under way: class, goal key, the update they are due, and what they build.
    pending: Vec<(u32, Option<[u32; 5]>, u64, WorkData)>,
}

/// A build under way, as a snapshot keeps it.
#[derive(serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
enum WorkData {
    Roadmap {
        radius: f32,
        margin: f32,
    },
    RoadmapField {
        target: Vec2,
    },
    FlowGrid {
        geometry: crate::flow_field::FlowGeometry,
    },
    FlowField {
        goal: Goal,
    },
}

/// Cached fields: each one's goal key and the update that last used it.
type FieldUses = Vec<([u32; 5], u64)>;

impl Guidance {
    /// What a snapshot keeps.
    pub fn data(&self) -> GuidanceData {
        let uses =
            |fields: Vec<(&GoalKey, u64)>| fields.into_iter().map(|(k, u)| (k.0, u)).collect();
        GuidanceData {
            epoch: self.epoch,
            tick: self.tick,
            goal_bounds: self.goal_bounds,
            peak_bytes: self.peak_bytes,
            roadmaps: self
                .roadmaps
                .iter()
                .map(|(&c, e)| {
                    let fields = e.fields.iter().map(|(k, f)| (k, f.last_used())).collect();
                    (c, e.map.radius(), uses(fields))
                })
                .collect(),
            flows: self
                .flows
                .iter()
                .map(|(&c, e)| {
                    let fields = e.fields.iter().map(|(k, f)| (k, f.last_used())).collect();
                    (c, e.grid.geometry(), uses(fields))
                })
                .collect(),
            pending: self
                .pending
                .iter()
                .map(|p| {
                    let work = match &p.work {
                        Work::Roadmap { radius, margin } => WorkData::Roadmap {
                            radius: *radius,
                            margin: *margin,
                        },
                        Work::RoadmapField { target, .. } => {
                            WorkData::RoadmapField { target: *target }
                        }
                        Work::FlowGrid { geometry } => WorkData::FlowGrid {
                            geometry: *geometry,
                        },
                        Work::FlowField { goal, .. } => WorkData::FlowField { goal: *goal },
                    };
                    (p.class, p.key, p.due, work)
                })
                .collect(),
        }
    }

    /// The guidance `data` describes, rebuilt over `world`'s obstacles with `config`;
    /// refused, with the reason, if it names impossible roadmaps, grids or goals, or grids
    /// larger than the memory budget.
    pub fn restore(data: GuidanceData, world: &World, config: &NavConfig) -> Result<Self, String> {
        let obstacles = world.obstacles();
        let mut g = Guidance {
            seen: obstacles.revision(),
            epoch: data.epoch,
            tick: data.tick,
            goal_bounds: data.goal_bounds,
            peak_bytes: data.peak_bytes,
            ..Guidance::default()
        };
        let goal_of = |key: [u32; 5]| {
            GoalKey(key)
                .goal()
                .ok_or_else(|| format!("guidance names an impossible goal {key:?}"))
        };
        for (class, radius, fields) in data.roadmaps {
            if !(radius.is_finite() && radius > 0.0 && radius <= 1e3) {
                return Err(format!("roadmap radius {radius} is out of range"));
            }
            let map = Roadmap::build(obstacles, radius, config.roadmap.margin);
            g.bytes += map.bytes();
            let mut entry = RoadmapEntry {
                map: Arc::new(map),
                fields: BTreeMap::new(),
            };
            for (key, used) in fields {
                let Goal::Point(target) = goal_of(key)? else {
                    return Err(format!("a roadmap field's goal {key:?} is not a point"));
                };
                let field = entry.map.field(obstacles, target);
                g.bytes += field.bytes();
                entry.fields.insert(GoalKey(key), Cached::new(field, used));
            }
            g.roadmaps.insert(class, entry);
        }
        for (class, geometry, fields) in data.flows {
            let grid = FlowGrid::from_geometry(obstacles, geometry, config.memory_budget)?;
            g.bytes += grid.bytes();
            let mut entry = FlowEntry {
                grid: Arc::new(grid),
                fields: BTreeMap::new(),
            };
            for (key, used) in fields {
                let field = FlowField::new(&entry.grid, &goal_of(key)?);
                g.bytes += field.bytes();
                entry.fields.insert(GoalKey(key), Cached::new(field, used));
            }
            g.flows.insert(class, entry);
        }
        let shared = Arc::new(obstacles.clone());
        for (class, key, due, work) in data.pending {
            let work = match work {
                WorkData::Roadmap { radius, margin } => {
                    let fine = |v: f32| (0.0..=1e3).contains(&v);
                    if !(fine(radius) && radius > 0.0 && fine(margin)) {
                        return Err(format!(
                            "a pending roadmap of radius {radius} is out of range"
                        ));
                    }
                    Work::Roadmap { radius, margin }
                }
                WorkData::RoadmapField { target } => {
                    let map = g.roadmaps.get(&class).map(|e| e.map.clone());
                    let map =
                        map.ok_or_else(|| format!("a pending field of no roadmap ({class})"))?;
                    g.bytes += RoadmapField::bytes_for(map.nodes().len());
                    Work::RoadmapField { map, target }
                }
                WorkData::FlowGrid { geometry } => {
                    // Checked as restored grids are (the cells are marked when it is due).
                    FlowGrid::from_geometry(&ObstacleSet::new(), geometry, config.memory_budget)?;
                    Work::FlowGrid { geometry }
                }
                WorkData::FlowField { goal } => {
                    let (lo, hi) = goal.bounds();
                    if !(lo.is_finite() && hi.is_finite()) {
                        return Err("a pending flow field's goal is not finite".into());
                    }
                    let grid = g.flows.get(&class).map(|e| e.grid.clone());
                    let grid =
                        grid.ok_or_else(|| format!("a pending field of no grid ({class})"))?;
                    g.bytes += grid.field_bytes();
                    Work::FlowField { grid, goal }
                }
            };
            let key_ok = key.is_none_or(|k| GoalKey(k).goal().is_some());
            if !key_ok {
                return Err(format!("a pending build names an impossible goal {key:?}"));
            }
            g.pending
                .push(Pending::deferred(class, key, work, due, &shared));
        }
        g.peak_bytes = g.peak_bytes.max(g.bytes);
        Ok(g)
    }
}
