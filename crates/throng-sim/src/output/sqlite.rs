//! `trajectories.sqlite`: JuPedSim's trajectory database (version 2), which PedPy loads with
//! `load_trajectory_from_jupedsim_sqlite` and `load_walkable_area_from_jupedsim_sqlite`.
//!
//! ```sql
//! CREATE TABLE trajectory_data (frame INTEGER NOT NULL, id INTEGER NOT NULL,
//!                               pos_x REAL NOT NULL, pos_y REAL NOT NULL,
//!                               ori_x REAL NOT NULL, ori_y REAL NOT NULL);
//! CREATE TABLE metadata (key TEXT NOT NULL UNIQUE PRIMARY KEY, value TEXT NOT NULL);
//! CREATE TABLE geometry (hash INTEGER NOT NULL, wkt TEXT NOT NULL);
//! CREATE TABLE frame_data (frame INTEGER NOT NULL, geometry_hash INTEGER NOT NULL);
//! ```
//!
//! - Frames are numbered consecutively: frame `f` is step `f · K` (`K = --record-every`), and
//!   `metadata.fps = 1 / (time_step · K)`. A final step that is not a multiple of `K` is in
//!   the CSV but not here, since it would not fall on the frame clock.
//! - `ori_x, ori_y` is the heading: the normalised velocity, or the last heading while the
//!   agent stands still ((1, 0) before it first moves).
//! - `geometry` holds one walkable area ([`super::geometry`]) and every frame of `frame_data`
//!   names it.
//!
//! The database is written in one transaction into a temporary file beside the destination,
//! then renamed into place.

use super::geometry::{self, Bounds};
use super::{FrameAgent, FrameSink};
use crate::atomic::{create_temp, TempGuard};
use glam::Vec2;
use rusqlite::{params, Connection, OpenFlags};
use std::collections::HashMap;
use std::io;
use std::path::{Path, PathBuf};
use throng_core::ObstacleKind;

const SCHEMA: &str = "
CREATE TABLE trajectory_data (frame INTEGER NOT NULL, id INTEGER NOT NULL,
                              pos_x REAL NOT NULL, pos_y REAL NOT NULL,
                              ori_x REAL NOT NULL, ori_y REAL NOT NULL);
CREATE TABLE metadata (key TEXT NOT NULL UNIQUE PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE geometry (hash INTEGER NOT NULL, wkt TEXT NOT NULL);
CREATE TABLE frame_data (frame INTEGER NOT NULL, geometry_hash INTEGER NOT NULL);
";

fn db_error(e: rusqlite::Error) -> io::Error {
    io::Error::other(format!("sqlite: {e}"))
}

/// Streams frames into `trajectories.sqlite` (a temporary file until [`SqliteSink::commit`]).
pub struct SqliteSink {
    conn: Connection,
    guard: TempGuard,
    dest: PathBuf,
    record_every: u64,
    frames: Vec<i64>,
    headings: HashMap<u32, Vec2>,
    bounds: Bounds,
}

impl std::fmt::Debug for SqliteSink {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SqliteSink")
            .field("dest", &self.dest)
            .field("frames", &self.frames.len())
            .finish_non_exhaustive()
    }
}

impl SqliteSink {
    /// Starts `dir/trajectories.sqlite` for a run stepping `time_step` seconds and recording
    /// every `record_every`-th step.
    pub fn create(dir: &Path, time_step: f32, record_every: u64) -> io::Result<Self> {
        let dest = dir.join("trajectories.sqlite");
        // Created empty (an empty file is an empty database) with `create_new`, so that
        // SQLite never opens a file someone else put there.
        let (file, tmp) = create_temp(&dest)?;
        drop(file);
        let guard = TempGuard::new(tmp);
        let conn = Connection::open_with_flags(
            guard.path(),
            OpenFlags::SQLITE_OPEN_READ_WRITE | OpenFlags::SQLITE_OPEN_NO_MUTEX,
        )
        .map_err(db_error)?;
        // The file only becomes visible by the final rename, so the journal would protect
        // nothing: turn it off for speed.
        conn.execute_batch("PRAGMA journal_mode = OFF; PRAGMA synchronous = OFF;")
            .map_err(db_error)?;
        conn.execute_batch("BEGIN")
            .and_then(|_| conn.execute_batch(SCHEMA))
            .map_err(db_error)?;
        let record_every = record_every.max(1);
        // The time step as written in the scene, so that fps is 10 and not 9.99999985.
        let dt = crate::simulation::decimal_f64(time_step);
        let fps = 1.0 / (dt * record_every as f64);
        conn.execute(
            "INSERT INTO metadata (key, value) VALUES ('version', '2'), ('fps', ?1)",
            params![fps.to_string()],
        )
        .map_err(db_error)?;
        Ok(SqliteSink {
            conn,
            guard,
            dest,
            record_every,
            frames: Vec::new(),
            headings: HashMap::new(),
            bounds: Bounds::EMPTY,
        })
    }

    /// Writes the geometry (from the scene's obstacles and `content`, everything that should
    /// be inside the walkable area), commits, and renames the file into place.
    pub fn commit(
        self,
        obstacles: &[(ObstacleKind, Vec<Vec2>)],
        content: Bounds,
    ) -> io::Result<PathBuf> {
        let SqliteSink {
            conn,
            guard,
            dest,
            frames,
            bounds,
            ..
        } = self;
        let mut all = content;
        all.merge(bounds);
        let wkt = geometry::to_wkt(&geometry::walkable_area(obstacles, all));
        let hash = fnv1a(wkt.as_bytes());
        conn.execute(
            "INSERT INTO geometry (hash, wkt) VALUES (?1, ?2)",
            params![hash, wkt],
        )
        .map_err(db_error)?;
        {
            let mut insert = conn
                .prepare("INSERT INTO frame_data (frame, geometry_hash) VALUES (?1, ?2)")
                .map_err(db_error)?;
            for frame in frames {
                insert.execute(params![frame, hash]).map_err(db_error)?;
            }
        }
        conn.execute_batch("COMMIT").map_err(db_error)?;
        conn.close().map_err(|(_, e)| db_error(e))?;
        guard.persist(&dest)?;
        Ok(dest)
    }
}

impl FrameSink for SqliteSink {
    fn frame(&mut self, step: u64, agents: &[FrameAgent]) -> io::Result<()> {
        if !step.is_multiple_of(self.record_every) {
            return Ok(());
        }
        let frame = (step / self.record_every) as i64;
        let mut insert = self
            .conn
            .prepare_cached(
                "INSERT INTO trajectory_data (frame, id, pos_x, pos_y, ori_x, ori_y) \
                 VALUES (?1, ?2, ?3, ?4, ?5, ?6)",
            )
            .map_err(db_error)?;
        for a in agents {
            self.bounds.add(a.position);
            let heading = self.headings.entry(a.id).or_insert(Vec2::X);
            let speed = a.velocity.length();
            if speed > 1e-6 {
                *heading = a.velocity / speed;
            }
            insert
                .execute(params![
                    frame,
                    a.id,
                    a.position.x as f64,
                    a.position.y as f64,
                    heading.x as f64,
                    heading.y as f64
                ])
                .map_err(db_error)?;
        }
        self.frames.push(frame);
        Ok(())
    }
}

/// 64-bit FNV-1a, as a signed integer for SQLite.
fn fnv1a(bytes: &[u8]) -> i64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h as i64
}
