//! The JSON messages of a recording and their embedded JSON schemas.
//!
//! Every message is a JSON object; every channel carries a `jsonschema` schema so that
//! Foxglove and the `mcap` readers can decode it without this crate. JSON has no NaN or
//! infinity: serde_json writes a non-finite number as `null`, and the reader turns a
//! `null` number back into NaN.

use std::collections::BTreeMap;

use serde::{Deserialize, Deserializer, Serialize};
use serde_json::{Value, json};

/// Schema name of the per-agent state messages.
pub const AGENT_STATE_SCHEMA: &str = "formation.AgentState";
/// Schema name of the network metric messages.
pub const NETWORK_SCHEMA: &str = "formation.NetworkMetrics";
/// Schema name of the event messages.
pub const EVENT_SCHEMA: &str = "formation.Event";
/// Schema name of Foxglove's log lines.
pub const LOG_SCHEMA: &str = "foxglove.Log";
/// Schema name of Foxglove's frame transforms.
pub const FRAME_TRANSFORM_SCHEMA: &str = "foxglove.FrameTransform";

/// Reads a number that may have been written as `null` (a non-finite value) as NaN.
fn number<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// A time stamp as Foxglove writes it: whole seconds and nanoseconds.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq)]
pub struct Stamp {
    /// Whole seconds.
    pub sec: u32,
    /// Nanoseconds, `0..1e9`.
    pub nsec: u32,
}

impl Stamp {
    /// Splits a time in nanoseconds; `None` if the seconds do not fit in `u32`.
    pub fn from_nanos(ns: u64) -> Option<Self> {
        let sec = u32::try_from(ns / 1_000_000_000).ok()?;
        let nsec = u32::try_from(ns % 1_000_000_000).ok()?;
        Some(Self { sec, nsec })
    }
}

/// A 3-vector with named components.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub struct Vec3 {
    /// First component.
    #[serde(deserialize_with = "number")]
    pub x: f64,
    /// Second component.
    #[serde(deserialize_with = "number")]
    pub y: f64,
    /// Third component.
    #[serde(deserialize_with = "number")]
    pub z: f64,
}

impl From<[f64; 3]> for Vec3 {
    fn from([x, y, z]: [f64; 3]) -> Self {
        Self { x, y, z }
    }
}

impl From<Vec3> for [f64; 3] {
    fn from(v: Vec3) -> Self {
        [v.x, v.y, v.z]
    }
}

/// A quaternion in Foxglove's field order `x, y, z, w`.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq)]
pub struct Quat {
    /// `x` (first vector component).
    #[serde(deserialize_with = "number")]
    pub x: f64,
    /// `y` (second vector component).
    #[serde(deserialize_with = "number")]
    pub y: f64,
    /// `z` (third vector component).
    #[serde(deserialize_with = "number")]
    pub z: f64,
    /// `w` (scalar part).
    #[serde(deserialize_with = "number")]
    pub w: f64,
}

impl Quat {
    /// From the `(w, x, y, z)` order.
    pub fn from_wxyz([w, x, y, z]: [f64; 4]) -> Self {
        Self { x, y, z, w }
    }
}

/// One agent's state message as read back: its named words.
#[derive(Clone, Debug, Deserialize, PartialEq)]
pub struct AgentState {
    /// Simulation time as a time stamp.
    pub timestamp: Stamp,
    /// Simulation time \[s\], exact.
    #[serde(deserialize_with = "number")]
    pub time: f64,
    /// Agent index.
    pub agent: u32,
    /// The plant's state words by name.
    pub state: BTreeMap<String, Option<f64>>,
    /// The command words by name.
    pub command: BTreeMap<String, Option<f64>>,
    /// The law's estimates by name.
    pub estimates: BTreeMap<String, Option<f64>>,
}

/// One agent's state message as written, borrowing the sample.
#[derive(Serialize)]
pub struct AgentStateOut<'a> {
    /// Simulation time as a time stamp.
    pub timestamp: Stamp,
    /// Simulation time \[s\], exact.
    pub time: f64,
    /// Agent index.
    pub agent: u32,
    /// The plant's state words by name.
    pub state: NamedValues<'a>,
    /// The command words by name.
    pub command: NamedValues<'a>,
    /// The law's estimates by name.
    pub estimates: NamedValues<'a>,
}

/// Values written as a JSON object keyed by their names, in the names' order.
pub struct NamedValues<'a> {
    /// The keys.
    pub names: &'a [String],
    /// The values, as many as the names.
    pub values: &'a [f64],
}

impl Serialize for NamedValues<'_> {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = serializer.serialize_map(Some(self.names.len()))?;
        for (name, value) in self.names.iter().zip(self.values) {
            map.serialize_entry(name, value)?;
        }
        map.end()
    }
}

/// The network metrics message as written: the time, then one field per metric.
pub struct NetworkOut<'a> {
    /// Simulation time as a time stamp.
    pub timestamp: Stamp,
    /// Simulation time \[s\], exact.
    pub time: f64,
    /// The metrics.
    pub values: NamedValues<'a>,
}

impl Serialize for NetworkOut<'_> {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let n = self.values.names.len();
        let mut map = serializer.serialize_map(Some(n + 2))?;
        map.serialize_entry("timestamp", &self.timestamp)?;
        map.serialize_entry("time", &self.time)?;
        for (name, value) in self.values.names.iter().zip(self.values.values) {
            map.serialize_entry(name, value)?;
        }
        map.end()
    }
}

/// The network metrics message as read back.
#[derive(Clone, Debug, Deserialize, PartialEq)]
pub struct Network {
    /// Simulation time as a time stamp.
    pub timestamp: Stamp,
    /// Simulation time \[s\], exact.
    #[serde(deserialize_with = "number")]
    pub time: f64,
    /// The metrics by name.
    #[serde(flatten)]
    pub values: BTreeMap<String, Option<f64>>,
}

/// An event message.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct EventMessage {
    /// Simulation time as a time stamp.
    pub timestamp: Stamp,
    /// Simulation time \[s\], exact.
    #[serde(deserialize_with = "number")]
    pub time: f64,
    /// The agent concerned.
    pub agent: u32,
    /// Machine-readable kind.
    pub kind: String,
    /// Human-readable detail.
    pub detail: String,
}

/// Foxglove's `foxglove.Log` message: an event as a line in Foxglove's log panel.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Log<'a> {
    /// Time stamp of the line.
    pub timestamp: Stamp,
    /// Foxglove's log level: 1 debug, 2 info, 3 warning, 4 error, 5 fatal.
    pub level: u8,
    /// The line: `kind: detail`.
    pub message: String,
    /// The source: the agent's frame name.
    pub name: &'a str,
    /// Source file (empty).
    pub file: &'a str,
    /// Source line (0).
    pub line: u32,
}

/// Foxglove's `warning` log level.
pub const LOG_WARNING: u8 = 3;

/// Foxglove's `foxglove.FrameTransform` message.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct FrameTransform {
    /// Time stamp of the transform.
    pub timestamp: Stamp,
    /// Name of the parent frame.
    pub parent_frame_id: String,
    /// Name of the child frame.
    pub child_frame_id: String,
    /// Translation of the child frame in the parent frame \[m\].
    pub translation: Vec3,
    /// Rotation of the child frame in the parent frame.
    pub rotation: Quat,
}

fn stamp_schema(description: &str) -> Value {
    json!({
        "type": "object",
        "title": "time",
        "description": description,
        "properties": {
            "sec": { "type": "integer", "minimum": 0 },
            "nsec": { "type": "integer", "minimum": 0, "maximum": 999_999_999 }
        }
    })
}

fn vec3_schema(description: &str) -> Value {
    json!({
        "type": "object",
        "title": "foxglove.Vector3",
        "description": description,
        "properties": {
            "x": { "type": "number", "description": "x coordinate length" },
            "y": { "type": "number", "description": "y coordinate length" },
            "z": { "type": "number", "description": "z coordinate length" }
        }
    })
}

fn quat_schema(description: &str) -> Value {
    json!({
        "type": "object",
        "title": "foxglove.Quaternion",
        "description": description,
        "properties": {
            "x": { "type": "number", "description": "x value" },
            "y": { "type": "number", "description": "y value" },
            "z": { "type": "number", "description": "z value" },
            "w": { "type": "number", "description": "w value" }
        }
    })
}

fn numbers(names: &[String], description: &str) -> Value {
    let properties: serde_json::Map<String, Value> = names
        .iter()
        .map(|name| (name.clone(), json!({ "type": "number" })))
        .collect();
    json!({ "type": "object", "description": description, "properties": properties })
}

/// The JSON schema of one agent's state, listing its named words.
pub fn agent_state_schema(state: &[String], command: &[String], estimates: &[String]) -> Value {
    json!({
        "title": AGENT_STATE_SCHEMA,
        "description": "State of one agent: its plant's state, its command and the law's estimates, by name",
        "type": "object",
        "properties": {
            "timestamp": stamp_schema("Simulation time"),
            "time": { "type": "number", "description": "Simulation time [s]" },
            "agent": { "type": "integer", "minimum": 0, "description": "Agent index" },
            "state": numbers(state, "The plant's state words"),
            "command": numbers(command, "The command applied"),
            "estimates": numbers(estimates, "The law's estimates")
        }
    })
}

/// The JSON schema of the network metrics, one number per metric.
pub fn network_schema(metrics: &[String]) -> Value {
    let mut properties = serde_json::Map::new();
    properties.insert("timestamp".to_owned(), stamp_schema("Simulation time"));
    properties.insert(
        "time".to_owned(),
        json!({ "type": "number", "description": "Simulation time [s]" }),
    );
    for m in metrics {
        properties.insert(m.clone(), json!({ "type": "number" }));
    }
    json!({
        "title": NETWORK_SCHEMA,
        "description": "Network-wide metrics computed by the observer",
        "type": "object",
        "properties": properties
    })
}

/// The JSON schema of the events.
pub fn event_schema() -> Value {
    json!({
        "title": EVENT_SCHEMA,
        "description": "Something that happened during a run",
        "type": "object",
        "properties": {
            "timestamp": stamp_schema("Simulation time"),
            "time": { "type": "number", "description": "Simulation time [s]" },
            "agent": { "type": "integer", "minimum": 0, "description": "The agent concerned" },
            "kind": { "type": "string", "description": "Machine-readable kind" },
            "detail": { "type": "string", "description": "Human-readable detail" }
        }
    })
}

/// The JSON schema of `foxglove.Log`, from its documented fields.
pub fn log_schema() -> Value {
    json!({
        "title": LOG_SCHEMA,
        "description": "A log message",
        "type": "object",
        "properties": {
            "timestamp": stamp_schema("Timestamp of log message"),
            "level": {
                "title": "foxglove.LogLevel",
                "description": "Log level",
                "oneOf": [
                    { "title": "UNKNOWN", "const": 0 },
                    { "title": "DEBUG", "const": 1 },
                    { "title": "INFO", "const": 2 },
                    { "title": "WARNING", "const": 3 },
                    { "title": "ERROR", "const": 4 },
                    { "title": "FATAL", "const": 5 }
                ]
            },
            "message": { "type": "string", "description": "Log message" },
            "name": { "type": "string", "description": "Process or node name" },
            "file": { "type": "string", "description": "Filename" },
            "line": { "type": "integer", "minimum": 0, "description": "Line number in the file" }
        }
    })
}

/// The JSON schema of `foxglove.FrameTransform`, from its documented fields.
pub fn frame_transform_schema() -> Value {
    json!({
        "title": FRAME_TRANSFORM_SCHEMA,
        "description": "A transform between two reference frames in 3D space",
        "type": "object",
        "properties": {
            "timestamp": stamp_schema("Timestamp of transform"),
            "parent_frame_id": { "type": "string", "description": "Name of the parent frame" },
            "child_frame_id": { "type": "string", "description": "Name of the child frame" },
            "translation": vec3_schema("Translation component of the transform"),
            "rotation": quat_schema("Rotation component of the transform")
        }
    })
}

#[cfg(test)]
#[allow(clippy::float_cmp, reason = "round trips are exact")]
mod tests {
    use super::*;

    #[test]
    fn null_numbers_read_back_as_nan() {
        let v: Vec3 = serde_json::from_str(r#"{"x":null,"y":1.5,"z":-0.0}"#).unwrap();
        assert!(v.x.is_nan());
        assert_eq!(v.y, 1.5);
    }

    #[test]
    fn non_finite_numbers_are_written_as_null() {
        let s = serde_json::to_string(&Vec3::from([f64::NAN, f64::INFINITY, 2.0])).unwrap();
        assert_eq!(s, r#"{"x":null,"y":null,"z":2.0}"#);
    }

    #[test]
    fn stamp_splits_nanoseconds() {
        assert_eq!(
            Stamp::from_nanos(3_250_000_001),
            Some(Stamp {
                sec: 3,
                nsec: 250_000_001
            })
        );
        assert_eq!(Stamp::from_nanos(u64::MAX), None);
    }

    #[test]
    fn foxglove_quaternion_field_order_is_xyzw() {
        let q = Quat::from_wxyz([0.5, 0.1, 0.2, 0.3]);
        let s = serde_json::to_string(&q).unwrap();
        assert_eq!(s, r#"{"x":0.1,"y":0.2,"z":0.3,"w":0.5}"#);
        assert_eq!([q.w, q.x, q.y, q.z], [0.5, 0.1, 0.2, 0.3]);
    }

    #[test]
    fn schemas_are_titled_with_their_names() {
        assert_eq!(frame_transform_schema()["title"], FRAME_TRANSFORM_SCHEMA);
        assert_eq!(network_schema(&["v".to_owned()])["title"], NETWORK_SCHEMA);
        assert_eq!(event_schema()["title"], EVENT_SCHEMA);
        assert_eq!(log_schema()["title"], LOG_SCHEMA);
        let s = agent_state_schema(&[], &[], &["J11".to_owned()]);
        assert_eq!(s["title"], AGENT_STATE_SCHEMA);
        assert_eq!(
            s["properties"]["estimates"]["properties"]["J11"]["type"],
            "number"
        );
    }
}
