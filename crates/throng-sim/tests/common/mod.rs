//! Helpers shared by the simulation's tests: scenes, and a sink that keeps every frame.

#![allow(dead_code)]

use std::io;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use throng_scene::{parse_str, Format, Scene};
use throng_sim::{FrameAgent, FrameSink};

/// The repository root.
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A scene of `scenes/`.
pub fn shipped(name: &str) -> Scene {
    throng_scene::load(repo_root().join("scenes").join(name)).unwrap_or_else(|e| panic!("{e}"))
}

/// A scene of the shared test data, `testdata/scenes/`.
pub fn shared(name: &str) -> Scene {
    throng_scene::load(repo_root().join("testdata/scenes").join(name))
        .unwrap_or_else(|e| panic!("{e}"))
}

/// A scene from TOML text.
pub fn toml(text: &str) -> Scene {
    parse_str(text, Format::Toml, Path::new("test.toml")).unwrap_or_else(|e| panic!("{e}"))
}

/// One recorded state: its step and its agents, each as (id, x, y, vx, vy) bits.
pub type FrameBits = (u64, Vec<(u32, [u32; 4])>);

/// A sink that keeps every frame it is sent (clones share the frames).
#[derive(Clone, Debug, Default)]
pub struct Frames(Arc<Mutex<Vec<FrameBits>>>);

impl Frames {
    /// The frames so far.
    pub fn take(&self) -> Vec<FrameBits> {
        std::mem::take(&mut *self.0.lock().unwrap())
    }
}

impl FrameSink for Frames {
    fn frame(&mut self, step: u64, agents: &[FrameAgent]) -> io::Result<()> {
        let agents = agents
            .iter()
            .map(|a| {
                let (p, v) = (a.position, a.velocity);
                (a.id, [p.x, p.y, v.x, v.y].map(f32::to_bits))
            })
            .collect();
        self.0.lock().unwrap().push((step, agents));
        Ok(())
    }
}
