//! The per-agent keys that `[defaults]`, agents, groups and spawners each take: every field
//! of core's [`AgentParams`], made from the list core makes that struct from
//! ([`throng_core::agent_param_fields!`]), and the scene's own four (`pref_speed`,
//! `goal_radius`, `navigation`, `on_arrival`), which describe an agent's plan rather than
//! its avoidance. A new field of `AgentParams` is therefore a key of every such table,
//! merged, defaulted and range-checked, with nothing written here.

use crate::error::SceneError;
use crate::limits::{self, Limit};
use crate::resolve::Resolver;
use std::ops::RangeInclusive;
use throng_core::AgentParams;
use throng_nav::{Navigation, OnArrival};

/// A value of an agent field, checked against the field's range.
pub(crate) trait FieldValue: Copy {
    /// Checks `self`, the value at `path`, against `range` (in `unit`).
    fn check(
        self,
        r: &Resolver<'_, '_>,
        path: &str,
        range: RangeInclusive<Self>,
        unit: &'static str,
    ) -> Result<(), SceneError>;
}

impl FieldValue for f32 {
    fn check(
        self,
        r: &Resolver<'_, '_>,
        path: &str,
        range: RangeInclusive<f32>,
        unit: &'static str,
    ) -> Result<(), SceneError> {
        r.number(path, self, &Limit::of(range, unit))
    }
}

impl FieldValue for bool {
    fn check(
        self,
        _r: &Resolver<'_, '_>,
        _path: &str,
        _range: RangeInclusive<bool>,
        _unit: &'static str,
    ) -> Result<(), SceneError> {
        Ok(())
    }
}

impl FieldValue for u32 {
    fn check(
        self,
        r: &Resolver<'_, '_>,
        path: &str,
        range: RangeInclusive<u32>,
        _unit: &'static str,
    ) -> Result<(), SceneError> {
        let (min, max) = (*range.start(), *range.end());
        if self > max {
            Err(r.err(path, format!("must be at most {max}, got {self}")))
        } else if self < min {
            Err(r.err(path, format!("must be at least {min}, got {self}")))
        } else {
            Ok(())
        }
    }
}

/// Makes [`AgentFields`] from core's list of agent parameters.
macro_rules! define_agent_fields {
    ( ; $( $(#[$doc:meta])* $name:ident : $ty:ty = $default:expr, $range:expr, $unit:literal; )* ) => {
        /// The per-agent settings one table sets: each of [`AgentParams`]'s fields, and
        /// the agent's plan (speed, goal radius, navigation, what it does on arrival).
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        pub(crate) struct AgentFields {
            $( pub $name: Option<$ty>, )*
            /// Preferred walking speed, m/s.
            pub pref_speed: Option<f32>,
            /// Distance from a point goal that counts as arrived, m.
            pub goal_radius: Option<f32>,
            pub navigation: Option<Navigation>,
            pub on_arrival: Option<OnArrival>,
        }

        impl AgentFields {
            /// `self` where set, `base` elsewhere.
            pub fn over(self, base: AgentFields) -> AgentFields {
                AgentFields {
                    $( $name: self.$name.or(base.$name), )*
                    pref_speed: self.pref_speed.or(base.pref_speed),
                    goal_radius: self.goal_radius.or(base.goal_radius),
                    navigation: self.navigation.or(base.navigation),
                    on_arrival: self.on_arrival.or(base.on_arrival),
                }
            }

            /// The avoidance parameters: those set here, the built-in defaults
            /// ([`AgentParams::default`]) elsewhere.
            pub fn params(&self) -> AgentParams {
                let d = AgentParams::default();
                AgentParams {
                    $( $name: self.$name.unwrap_or(d.$name), )*
                }
            }

            /// Checks every field set against its range; `at(key)` is the path of the key
            /// in the file.
            pub fn check(
                &self,
                r: &Resolver<'_, '_>,
                at: impl Fn(&'static str) -> String,
            ) -> Result<(), SceneError> {
                $(
                    if let Some(v) = self.$name {
                        FieldValue::check(v, r, &at(stringify!($name)), $range, $unit)?;
                    }
                )*
                if let Some(v) = self.pref_speed {
                    r.number(&at("pref_speed"), v, &limits::SPEED)?;
                }
                if let Some(v) = self.goal_radius {
                    r.number(&at("goal_radius"), v, &limits::LENGTH)?;
                }
                Ok(())
            }
        }
    };
}

throng_core::agent_param_fields!(define_agent_fields {});

/// Declares a file table that takes every agent field beside its own. `$radius_key` is the
/// key of the agent radius: `"radius"`, or `"agent_radius"` in groups, where `radius` is the
/// circle's.
macro_rules! table_with_agent_fields {
    ($radius_key:tt; $(#[$m:meta])* pub(crate) struct $table:ident {
        $($(#[$fm:meta])* pub $f:ident : $t:ty,)*
    } ;
        $(#[$rdoc:meta])* radius : f32 = $rdefault:expr, $rrange:expr, $runit:literal;
        $( $(#[$doc:meta])* $name:ident : $ty:ty = $default:expr, $range:expr, $unit:literal; )*
    ) => {
        $(#[$m])*
        #[derive(Debug, serde::Deserialize)]
        #[serde(deny_unknown_fields)]
        pub(crate) struct $table {
            $($(#[$fm])* pub $f: $t,)*
            #[serde(rename = $radius_key)]
            pub radius: Option<f32>,
            $( pub $name: Option<$ty>, )*
            pub pref_speed: Option<f32>,
            pub goal_radius: Option<f32>,
            pub navigation: Option<throng_nav::Navigation>,
            pub on_arrival: Option<throng_nav::OnArrival>,
        }

        impl $table {
            /// The agent fields set in this table.
            pub fn agent_fields(&self) -> $crate::agent_fields::AgentFields {
                $crate::agent_fields::AgentFields {
                    radius: self.radius,
                    $( $name: self.$name, )*
                    pref_speed: self.pref_speed,
                    goal_radius: self.goal_radius,
                    navigation: self.navigation,
                    on_arrival: self.on_arrival,
                }
            }

            /// The key under which the agent radius is given in this table.
            pub const RADIUS_KEY: &'static str = $radius_key;
        }
    };
}

/// Declares a file table that takes every agent field beside its own (see
/// `table_with_agent_fields`): `with_agent_fields! { "radius"; struct … }`.
macro_rules! with_agent_fields {
    ($($table:tt)*) => {
        throng_core::agent_param_fields!(table_with_agent_fields { $($table)* });
    };
}
