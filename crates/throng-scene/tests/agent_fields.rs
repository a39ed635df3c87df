//! Every field of core's `AgentParams` is a key of every table that describes agents
//! (`[defaults]`, `[[agents]]`, `[[groups]]`, `[[spawners]]`), reaches the agents it
//! describes unchanged, leaves every other field at its default, and is range-checked
//! where it is written. Nothing here names a field: a field added to `AgentParams`
//! is tested by the same loops.

use serde_json::Value;
use std::path::Path;
use throng_scene::{parse_str, AgentParams, Format, Scene};

/// `AgentParams` as a JSON object, field by field.
fn fields(p: &AgentParams) -> serde_json::Map<String, Value> {
    match serde_json::to_value(p).unwrap() {
        Value::Object(map) => map,
        other => panic!("AgentParams serialises as {other}"),
    }
}

/// A value for `name` inside its range and unlike its default (half of it, 1 for 0, the
/// other truth value), as a TOML literal.
fn other_value(name: &str) -> Value {
    let default = fields(&AgentParams::default())[name].clone();
    if let Value::Bool(b) = default {
        return Value::Bool(!b);
    }
    match default.as_u64() {
        Some(0) => Value::from(1u64),
        Some(u) => Value::from(u / 2),
        None => {
            let f = default.as_f64().unwrap();
            Value::from(if f == 0.0 { 1.0 } else { f / 2.0 })
        }
    }
}

/// The scene with `key = value` in the table `table` (and nothing else of interest).
fn scene(table: &str, key: &str, value: &Value) -> String {
    let agent = "[[agents]]\nposition = [0.0, 0.0]\ngoals = []\n";
    match table {
        "defaults" => format!("[defaults]\n{key} = {value}\n{agent}"),
        "agents" => format!("{agent}{key} = {value}\n"),
        "groups" => format!(
            "[[groups]]\nkind = \"grid\"\norigin = [0.0, 0.0]\ncolumns = 1\nrows = 1\n\
             spacing = 5.0\ngoals = []\n{key} = {value}\n"
        ),
        "spawners" => format!(
            "[[spawners]]\nregion = {{ circle = {{ center = [0.0, 0.0], radius = 5.0 }} }}\n\
             rate = 1.0\ncount = 1\ngoals = []\n{key} = {value}\n"
        ),
        _ => unreachable!(),
    }
}

fn load(text: &str) -> Result<Scene, throng_scene::SceneError> {
    parse_str(text, Format::Toml, Path::new("fields.toml"))
}

/// The key of `field` in `table`: groups take the agents' radius as `agent_radius`.
fn key(table: &str, field: &str) -> String {
    if table == "groups" && field == "radius" {
        "agent_radius".into()
    } else {
        field.into()
    }
}

const TABLES: [&str; 4] = ["defaults", "agents", "groups", "spawners"];

#[test]
fn the_field_list_is_the_struct() {
    let mut names: Vec<String> = fields(&AgentParams::default())
        .into_iter()
        .map(|(k, _)| k)
        .collect();
    let mut listed = AgentParams::FIELDS.to_vec();
    listed.sort_unstable();
    names.sort_unstable();
    assert_eq!(listed, names);
}

#[test]
fn every_agent_param_is_a_key_of_every_agent_table() {
    let defaults = fields(&AgentParams::default());
    for table in TABLES {
        for &field in AgentParams::FIELDS {
            let value = other_value(field);
            let text = scene(table, &key(table, field), &value);
            let scene = load(&text).unwrap_or_else(|e| panic!("{table}.{field}: {e}\n{text}"));
            let params = match table {
                "spawners" => scene.spawners[0].params,
                _ => scene.agents[0].params,
            };
            let got = fields(&params);
            for (name, default) in &defaults {
                let expected = if name == field { &value } else { default };
                // f32 fields go through f32: compare as f32.
                let same = match (got[name].as_f64(), expected.as_f64()) {
                    (Some(a), Some(b)) => a as f32 == b as f32,
                    _ => got[name] == *expected,
                };
                assert!(
                    same,
                    "{table}: setting {field} made {name} {} instead of {expected}",
                    got[name]
                );
            }
        }
    }
}

#[test]
fn every_bounded_agent_param_is_refused_beyond_its_range_where_it_is_written() {
    for table in TABLES {
        for &field in AgentParams::FIELDS {
            // A probe too large for every bounded field; an unbounded u32 has no such value.
            let default = fields(&AgentParams::default())[field].clone();
            if default.is_boolean() {
                continue;
            }
            let too_big = if default.is_u64() {
                let mut map = fields(&AgentParams::default());
                map.insert(field.into(), Value::from(u32::MAX));
                // Deserialising checks the ranges: an unbounded field takes any u32.
                if serde_json::from_value::<AgentParams>(Value::Object(map)).is_ok() {
                    continue;
                }
                Value::from(u32::MAX)
            } else {
                Value::from(1e38)
            };
            let k = key(table, field);
            let text = scene(table, &k, &too_big);
            let err = load(&text).expect_err(&text).to_string();
            assert!(
                err.contains(table) && err.contains(&k) && err.contains("at most"),
                "{table}.{field}: {err}"
            );
        }
    }
}

#[test]
fn deserialised_params_are_checked_like_constructed_ones() {
    let read = |json: &str| serde_json::from_str::<AgentParams>(json);
    assert_eq!(read("{}").unwrap(), AgentParams::default());
    assert_eq!(read(r#"{"radius": 0.5}"#).unwrap().radius, 0.5);
    let err = read(r#"{"radius": -3}"#).unwrap_err().to_string();
    assert!(
        err.contains("radius must be between 0.001 and 1000 m, got -3"),
        "{err}"
    );
    assert!(read(r#"{"max_neighbors": 5000}"#).is_err());
    assert!(read(r#"{"radiuss": 1}"#).is_err());
    // A round trip keeps every field.
    let p = AgentParams {
        layer: 6,
        priority: 3.0,
        ..AgentParams::RVO2_BLOCKS
    };
    assert_eq!(read(&serde_json::to_string(&p).unwrap()).unwrap(), p);
    let step = |json: &str| serde_json::from_str::<throng_core::StepParams>(json);
    assert!(step(r#"{"time_step": 1e38}"#).is_err());
    assert_eq!(step(r#"{"time_step": 0.1}"#).unwrap().time_step, 0.1);
}
