//! Stall detection: an agent far from its goal that has stopped getting closer.
//!
//! Progress is measured on the navigator's estimate of the remaining path (straight-line
//! distance for direct agents, path length for roadmap and flow-field agents, so walking
//! away from the goal to get round a wall is progress). A window opens at the agent's
//! current remaining distance; if within [`StallConfig::window`] seconds of simulated time
//! the distance has not dropped by [`StallConfig::min_progress`] × `pref_speed` × window, the
//! agent is stalled and the window starts again; enough progress also starts it again.
//! Agents within [`StallConfig::far_factor`] goal radii of their goal are never stalled
//! (they are arriving, perhaps in a crowd at the goal).

/// When an agent counts as stalled, and how long it is helped.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct StallConfig {
    /// Whether stalls are detected at all. Default true.
    pub enabled: bool,
    /// Simulated time over which progress is measured, s. Default 5.
    pub window: f32,
    /// Progress required per window, as a fraction of the distance the agent would walk
    /// unhindered in it (`pref_speed × window`). Default 0.1.
    pub min_progress: f32,
    /// Agents nearer their goal than this many goal radii (or agent radii, if larger) are
    /// not checked. Default 2.
    pub far_factor: f32,
    /// How long a stalled agent's detour lasts, s. Default 5.
    pub detour_time: f32,
}

impl Default for StallConfig {
    fn default() -> Self {
        StallConfig {
            enabled: true,
            window: 5.0,
            min_progress: 0.1,
            far_factor: 2.0,
            detour_time: 5.0,
        }
    }
}

/// One agent's progress window.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct StallTracker {
    /// Remaining distance when the window opened, m (NaN before the first observation).
    #[cfg_attr(feature = "serde", serde(with = "crate::snapshot::unknown"))]
    start_distance: f32,
    /// Simulated time when the window opened, s.
    start_time: f64,
    /// Whether the last window ended without progress (and none has been made since).
    stalled: bool,
}

impl Default for StallTracker {
    fn default() -> Self {
        StallTracker {
            start_distance: f32::NAN,
            start_time: 0.0,
            stalled: false,
        }
    }
}

impl StallTracker {
    /// A tracker with no window open.
    pub fn new() -> Self {
        Self::default()
    }

    /// Forgets the window (the goal changed) and the stalled state.
    pub fn reset(&mut self) {
        *self = Self::default();
    }

    /// Whether the agent is stalled now: its last window ended without progress and it has
    /// made none since.
    pub fn is_stalled(&self) -> bool {
        self.stalled
    }

    /// Records the agent's `remaining` distance to its goal (m) at simulated `time` (s);
    /// `far` says whether it is far enough from the goal to be checked, `pref_speed` is its
    /// walking speed (m/s). Returns true when this observation closes a window without
    /// progress: the agent has stalled (again).
    pub fn observe(
        &mut self,
        config: &StallConfig,
        time: f64,
        remaining: f32,
        far: bool,
        pref_speed: f32,
    ) -> bool {
        if !config.enabled || !far || !remaining.is_finite() || self.start_distance.is_nan() {
            self.open(time, remaining);
            self.stalled &= far && remaining.is_finite();
            return false;
        }
        let needed = config.min_progress * pref_speed * config.window;
        if remaining <= self.start_distance - needed {
            self.open(time, remaining);
            self.stalled = false;
            return false;
        }
        if time - self.start_time >= f64::from(config.window) {
            self.open(time, remaining);
            self.stalled = true;
            return true;
        }
        false
    }

    /// Closes the current window without judging it (the way the remaining distance is
    /// measured changed, e.g. a detour began); the next observation opens a new one. The
    /// stalled state is kept.
    pub fn restart(&mut self) {
        self.start_distance = f32::NAN;
    }

    fn open(&mut self, time: f64, remaining: f32) {
        self.start_distance = remaining;
        self.start_time = time;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stuck_agent_stalls_once_per_window_and_progress_clears_it() {
        let config = StallConfig::default();
        let mut t = StallTracker::new();
        let mut stalls = Vec::new();
        for step in 0..=100 {
            let time = step as f64 * 0.25;
            if t.observe(&config, time, 10.0, true, 1.0) {
                stalls.push(time);
            }
        }
        assert_eq!(stalls, [5.0, 10.0, 15.0, 20.0, 25.0]);
        assert!(t.is_stalled());
        // Walking at half speed is progress.
        for step in 101..200 {
            let time = step as f64 * 0.25;
            let remaining = 10.0 - 0.5 * (time - 25.0) as f32;
            assert!(!t.observe(&config, time, remaining, true, 1.0));
        }
        assert!(!t.is_stalled());
    }

    #[test]
    fn agents_near_their_goal_are_not_checked() {
        let config = StallConfig::default();
        let mut t = StallTracker::new();
        for step in 0..100 {
            assert!(!t.observe(&config, step as f64, 1.0, false, 1.0));
        }
        let off = StallConfig {
            enabled: false,
            ..config
        };
        for step in 0..100 {
            assert!(!t.observe(&off, step as f64, 10.0, true, 1.0));
        }
    }
}
