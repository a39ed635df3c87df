//! Agent and simulation parameters, with their units and defaults.

use std::fmt;
use std::ops::RangeInclusive;

/// Calls `$callback! { $($prefix)* ; FIELDS }`, where FIELDS lists every field of
/// [`AgentParams`] in order, each as `$(#[doc])* name: type = default, range, "unit";`
/// (`range` an inclusive range of the field's type, `unit` as in [`ParamError::unit`]).
///
/// This list is the one home of the per-agent settings: the struct, its defaults and its
/// checks are made from it below, and the scene crate makes from it the keys scene files
/// take, so a new field is one entry here (and its use in the step). `radius` stays first:
/// the scene crate takes it apart from the rest, since groups spell it `agent_radius`.
#[doc(hidden)]
#[macro_export]
macro_rules! agent_param_fields {
    ($callback:ident { $($prefix:tt)* }) => {
        $callback! { $($prefix)* ;
            /// Radius of the agent's disc, m. Default 1.5.
            radius: f32 = 1.5, $crate::limits::RADIUS, "m";
            /// Largest speed the agent may take, m/s. Default 2.
            max_speed: f32 = 2.0, $crate::limits::SPEED, "m/s";
            /// Other agents farther than this (centre to centre) are ignored, m. Default 15.
            neighbor_dist: f32 = 15.0, $crate::limits::NEIGHBOR_DIST, "m";
            /// At most this many nearest agents are avoided. Default 10.
            max_neighbors: u32 = 10, $crate::limits::MAX_NEIGHBORS, "";
            /// How far ahead collisions with agents are avoided, s. Default 10.
            time_horizon: f32 = 10.0, $crate::limits::TIME_HORIZON, "s";
            /// How far ahead collisions with obstacles are avoided, s. Default 10.
            time_horizon_obst: f32 = 10.0, $crate::limits::TIME_HORIZON, "s";
            /// Avoidance priority (Throng mode): of two agents, the one with the higher
            /// priority takes the smaller share of the avoidance, `theirs / (mine + theirs)`;
            /// an agent of priority 0 yields entirely, unless the other is 0 too. Default 1.
            priority: f32 = 1.0, $crate::limits::PRIORITY, "";
            /// Avoidance layers the agent belongs to (a bit set). Default 1. Layers apply in
            /// both modes (RVO2 has none; with the defaults nothing changes).
            layer: u32 = 1, 0..=u32::MAX, "";
            /// Layers the agent avoids: it ignores agents whose layers do not meet this mask.
            /// Default all.
            avoid_mask: u32 = u32::MAX, 0..=u32::MAX, "";
            /// Locked (kinematic): the agent moves exactly at its preferred velocity (up to
            /// `max_speed`), never yields and is never pushed, and the agents round it take
            /// all of the avoidance between them. Obstacles do not stop it either: keeping
            /// a locked agent out of walls is the game's business. For a player or a
            /// vehicle the game drives; with a zero velocity, a paused agent. Default false.
            locked: bool = false, false..=true, "";
            /// Kinematic: the game sets the agent's position and velocity every frame, and
            /// the step neither moves it nor changes its velocity; the agents round it avoid
            /// it as a locked one (taking all of the avoidance), from the velocity the game
            /// gave it. Default false.
            kinematic: bool = false, false..=true, "";
            /// Paused: the agent stands still whatever its preferred velocity (its velocity
            /// is zero after a step), and the agents round it avoid it as a static one,
            /// taking all of the avoidance. Its plan and preferred velocity are kept for when
            /// it resumes. Default false.
            paused: bool = false, false..=true, "";
        }
    };
}

/// Makes [`AgentParams`], its defaults and its checks from [`agent_param_fields!`].
macro_rules! define_agent_params {
    ( ; $( $(#[$doc:meta])* $name:ident : $ty:ty = $default:expr, $range:expr, $unit:literal; )* ) => {
        /// The parameters of one agent: every per-agent setting, in one place. Every field
        /// can be set per agent; a world's defaults (see
        /// [`World::set_agent_defaults`](crate::World::set_agent_defaults)) apply to agents
        /// added without their own, as RVO2's `setAgentDefaults`. Each field's range is in
        /// [`limits`] and checked by [`AgentParams::validate`].
        ///
        /// The defaults are those of RVO2's Circle example, in layer 1, avoiding every
        /// layer, with priority 1.
        ///
        /// A new per-agent setting is one entry, with its doc, default, range and unit, in
        /// the list these fields are made from (`agent_param_fields!` in `params.rs`) and,
        /// if the step reads it, a use in the step: the world stores agents' parameters as
        /// they are given, and scene files take every field by its name.
        ///
        /// Deserialised parameters are checked like constructed ones: a value out of its
        /// range is an error, not a world waiting to fail.
        #[derive(Clone, Copy, Debug, PartialEq)]
        #[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
        #[cfg_attr(feature = "serde", serde(try_from = "unchecked::AgentParams"))]
        pub struct AgentParams {
            $( $(#[$doc])* pub $name: $ty, )*
        }

        #[cfg(feature = "serde")]
        impl From<AgentParams> for unchecked::AgentParams {
            fn from(p: AgentParams) -> Self {
                unchecked::AgentParams { $( $name: p.$name, )* }
            }
        }

        #[cfg(feature = "serde")]
        impl TryFrom<unchecked::AgentParams> for AgentParams {
            type Error = ParamError;
            fn try_from(u: unchecked::AgentParams) -> Result<Self, ParamError> {
                let p = AgentParams { $( $name: u.$name, )* };
                p.validate()?;
                Ok(p)
            }
        }

        /// The fields as read, before their ranges are checked.
        #[cfg(feature = "serde")]
        mod unchecked {
            #[derive(serde::Deserialize)]
            #[serde(default, deny_unknown_fields)]
            pub struct AgentParams {
                $( pub $name: $ty, )*
            }

            impl Default for AgentParams {
                fn default() -> Self {
                    super::AgentParams::default().into()
                }
            }
        }

        impl AgentParams {
    /// Whether the step does not solve this agent's velocity: it is locked, kinematic or
    /// paused, avoids nobody, and its partners take all of the avoidance.
    #[inline(always)]
    pub fn fixed(&self) -> bool {
        self.locked | self.kinematic | self.paused
    }

            /// The agents of RVO2's Circle example (and the defaults): radius 1.5 m, max
            /// speed 2 m/s, neighbour distance 15 m, 10 neighbours, time horizons 10 s.
            pub const RVO2_CIRCLE: AgentParams = AgentParams { $( $name: $default, )* };

            /// The name of every field, in order, as scene files spell them.
            pub const FIELDS: &'static [&'static str] = &[ $( stringify!($name), )* ];

            /// Checks every field against its permitted range ([`limits`]).
            pub fn validate(&self) -> Result<(), ParamError> {
                $( Ranged::check_range(self.$name, stringify!($name), $range, $unit)?; )*
                Ok(())
            }
        }
    };
}

agent_param_fields!(define_agent_params {});

impl AgentParams {
    /// The agents of RVO2's Blocks example: radius 2 m, max speed 2 m/s, neighbour
    /// distance 15 m, 10 neighbours, time horizons 5 s.
    pub const RVO2_BLOCKS: AgentParams = AgentParams {
        radius: 2.0,
        max_speed: 2.0,
        neighbor_dist: 15.0,
        max_neighbors: 10,
        time_horizon: 5.0,
        time_horizon_obst: 5.0,
        ..AgentParams::RVO2_CIRCLE
    };

    /// Whether the agent's layers are the defaults (layer 1, avoiding every layer).
    pub fn default_layers(&self) -> bool {
        self.layer == 1 && self.avoid_mask == u32::MAX
    }
}

impl Default for AgentParams {
    fn default() -> Self {
        AgentParams::RVO2_CIRCLE
    }
}

/// The physical ranges of every parameter and coordinate, inclusive, in the unit named.
///
/// They are wide enough for any crowd, robot or game and narrow enough that ORCA's
/// arithmetic in f32 stays finite: no square, reciprocal or product of two of them
/// overflows or underflows. Values outside them are refused where they enter (parameters,
/// positions, velocities, obstacle vertices), so a world built from finite, in-range input
/// never holds a NaN or an infinity.
pub mod limits {
    use std::ops::RangeInclusive;

    /// Agent radius, m.
    pub const RADIUS: RangeInclusive<f32> = 1e-3..=1e3;
    /// Speeds (`max_speed`, a preferred speed), m/s.
    pub const SPEED: RangeInclusive<f32> = 0.0..=1e3;
    /// Neighbour search distance, m.
    pub const NEIGHBOR_DIST: RangeInclusive<f32> = 0.0..=1e5;
    /// Most agent neighbours one agent avoids.
    pub const MAX_NEIGHBORS: RangeInclusive<u32> = 0..=1024;
    /// Time horizons for agents and for obstacles, s.
    pub const TIME_HORIZON: RangeInclusive<f32> = 1e-3..=1e4;
    /// The time step, s.
    pub const TIME_STEP: RangeInclusive<f32> = 1e-4..=10.0;
    /// The right-hand bias, a ratio.
    pub const RIGHT_BIAS: RangeInclusive<f32> = 0.0..=1.0;
    /// Avoidance priority.
    pub const PRIORITY: RangeInclusive<f32> = 0.0..=1e30;
    /// Every coordinate of a position, goal or obstacle vertex lies within ± this, m: a
    /// world 20 000 km across, where f32 still resolves a metre.
    pub const COORDINATE: f32 = 1e7;
    /// Every component of a velocity or preferred velocity lies within ± this, m/s.
    pub const VELOCITY: f32 = 1e4;
    /// The shortest obstacle edge, m.
    pub const MIN_EDGE: f32 = 1e-4;
}

/// A parameter outside its permitted range.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    /// The field, as named in [`AgentParams`] or [`StepParams`].
    pub field: &'static str,
    /// The value given.
    pub value: f32,
    /// The smallest permitted value.
    pub min: f32,
    /// The largest permitted value.
    pub max: f32,
    /// The unit of the field (`"m"`, `"s"`, `"m/s"`, or `""`).
    pub unit: &'static str,
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        write!(
            f,
            "{} must be between {} and {}{unit}, got {}",
            self.field, self.min, self.max, self.value
        )
    }
}

impl std::error::Error for ParamError {}

/// A parameter type whose values are checked against an inclusive range and shown, in a
/// [`ParamError`], as a number.
trait Ranged: Copy + PartialOrd {
    /// The value as a number for a message.
    fn as_f32(self) -> f32;

    /// `Ok` when `self` lies in `range` (so never for NaN).
    fn check_range(
        self,
        field: &'static str,
        range: RangeInclusive<Self>,
        unit: &'static str,
    ) -> Result<(), ParamError> {
        if range.contains(&self) {
            Ok(())
        } else {
            Err(ParamError {
                field,
                value: self.as_f32(),
                min: range.start().as_f32(),
                max: range.end().as_f32(),
                unit,
            })
        }
    }
}

impl Ranged for f32 {
    fn as_f32(self) -> f32 {
        self
    }
}

impl Ranged for u32 {
    fn as_f32(self) -> f32 {
        self as f32
    }
}

impl Ranged for bool {
    fn as_f32(self) -> f32 {
        f32::from(u8::from(self))
    }
}

/// Parameters of the step itself.
///
/// Deserialised parameters are checked like constructed ones.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "UncheckedStepParams"))]
pub struct StepParams {
    /// Simulated time per step, s. Must be > 0. Default 0.25 (RVO2's examples).
    pub time_step: f32,
    /// Worlds with fewer agents than this are stepped on the calling thread only, since
    /// spreading a tiny step over threads costs more than it saves. Results are identical
    /// either way. Default 1024.
    pub serial_below: usize,
    /// Turns every Throng improvement off and keeps RVO2's exact behaviour (bit for bit, in
    /// f32 with RVO2's order of operations). Off by default: Throng then breaks symmetric
    /// deadlocks with a small bias for passing on the right, separates agents that still
    /// overlap after the velocity step (never into obstacles), and honours priorities.
    pub rvo2_compatible: bool,
    /// Throng mode only: how strongly an agent whose preferred velocity is blocked by an
    /// approaching agent leans to its right, as the ratio of the sideways to the forward
    /// component. Default 0.4 (≈ 22°): once agents no longer walk through each other, weaker
    /// leans left two-way corridors and head-on crowds locked face to face (0.1: the dense
    /// scene's jam never cleared; 0.5: a Blocks agent stayed stuck). Deterministic: the same
    /// situation always leans the same way.
    pub right_bias: f32,
    /// Throng mode only: the most Gauss–Seidel sweeps of overlap separation after each
    /// step (0 turns it off); sweeps stop early once no overlap is left, or once a few bring
    /// no progress. Default 20.
    pub separation_passes: u32,
}

impl Default for StepParams {
    fn default() -> Self {
        StepParams {
            time_step: 0.25,
            serial_below: 1024,
            rvo2_compatible: false,
            right_bias: 0.4,
            separation_passes: 20,
        }
    }
}

/// [`StepParams`] as read, before their ranges are checked.
#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
struct UncheckedStepParams {
    time_step: f32,
    serial_below: usize,
    rvo2_compatible: bool,
    right_bias: f32,
    separation_passes: u32,
}

#[cfg(feature = "serde")]
impl Default for UncheckedStepParams {
    fn default() -> Self {
        let d = StepParams::default();
        UncheckedStepParams {
            time_step: d.time_step,
            serial_below: d.serial_below,
            rvo2_compatible: d.rvo2_compatible,
            right_bias: d.right_bias,
            separation_passes: d.separation_passes,
        }
    }
}

#[cfg(feature = "serde")]
impl TryFrom<UncheckedStepParams> for StepParams {
    type Error = ParamError;
    fn try_from(u: UncheckedStepParams) -> Result<Self, ParamError> {
        let p = StepParams {
            time_step: u.time_step,
            serial_below: u.serial_below,
            rvo2_compatible: u.rvo2_compatible,
            right_bias: u.right_bias,
            separation_passes: u.separation_passes,
        };
        p.validate()?;
        Ok(p)
    }
}

impl StepParams {
    /// RVO2's exact behaviour with time step `time_step`, s.
    pub fn rvo2(time_step: f32) -> Self {
        StepParams {
            time_step,
            rvo2_compatible: true,
            ..StepParams::default()
        }
    }

    /// Checks every field against its permitted range ([`limits`]).
    pub fn validate(&self) -> Result<(), ParamError> {
        self.time_step
            .check_range("time_step", limits::TIME_STEP, "s")?;
        self.right_bias
            .check_range("right_bias", limits::RIGHT_BIAS, "")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_bad_values_name_the_field() {
        assert!(AgentParams::default().validate().is_ok());
        let bad = AgentParams {
            radius: -1.0,
            ..AgentParams::default()
        };
        let err = bad.validate().unwrap_err();
        assert_eq!(err.field, "radius");
        assert_eq!(
            err.to_string(),
            "radius must be between 0.001 and 1000 m, got -1"
        );
        let bad = AgentParams {
            time_horizon: f32::NAN,
            ..AgentParams::default()
        };
        assert_eq!(bad.validate().unwrap_err().field, "time_horizon");
        let zero_speed = AgentParams {
            max_speed: 0.0,
            ..AgentParams::default()
        };
        assert!(zero_speed.validate().is_ok());
        for (bad, field) in [
            (
                AgentParams {
                    radius: 1e38,
                    ..AgentParams::default()
                },
                "radius",
            ),
            (
                AgentParams {
                    max_neighbors: 1 << 20,
                    ..AgentParams::default()
                },
                "max_neighbors",
            ),
            (
                AgentParams {
                    time_horizon: 1e-9,
                    ..AgentParams::default()
                },
                "time_horizon",
            ),
        ] {
            assert_eq!(bad.validate().unwrap_err().field, field);
        }
        let step = StepParams {
            time_step: 1e38,
            ..StepParams::default()
        };
        assert_eq!(step.validate().unwrap_err().field, "time_step");
    }
}
