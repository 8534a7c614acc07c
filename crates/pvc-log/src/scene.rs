//! The run in 3D: what Foxglove's 3D panel shows next to the plots.
//!
//! - `/tf` (`foxglove.FrameTransforms`): the robot's link frames, parent link → child link
//!   per moving joint of the chain (and the tool frame), so that Foxglove's URDF layer,
//!   loaded with the same URDF, animates the robot. The caller computes the transforms
//!   (pvc-opt's `RobotModel`); this file only writes them.
//! - `/scene/tool_path` (`foxglove.SceneUpdate`): the tool path as line strips, one entity
//!   per path (`planned`, `followed`), in the root link's frame; a later message with the same
//!   entity id replaces the earlier one.
//!
//! Positions in m, rotations as unit quaternions `(x, y, z, w)`, colours RGBA in `[0, 1]`,
//! times in s of the run's time base. The JSON schemas name Foxglove's schemas and describe
//! the subset of their fields pvc writes (the field names and nesting are Foxglove's).

use std::io::{Seek, Write};

use serde::{Deserialize, Serialize};
use serde_json::{json, Value};

use crate::{seconds_to_ns, Channel, LogError, McapLog};

/// Topic of the link frames.
pub const TOPIC_TF: &str = "/tf";
/// Topic of the planned and followed tool paths.
pub const TOPIC_TOOL_PATH: &str = "/scene/tool_path";
/// Entity id of the planned tool path.
pub const PLANNED_PATH: &str = "planned";
/// Entity id of the followed (measured or simulated) tool path.
pub const FOLLOWED_PATH: &str = "followed";

/// One frame relative to its parent: `x_parent = R(rotation) x_child + translation`.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameTransform {
    /// Parent frame (a URDF link name).
    pub parent: String,
    /// Child frame (a URDF link name).
    pub child: String,
    /// Child origin in the parent frame (m).
    pub translation: [f64; 3],
    /// Rotation child → parent as a unit quaternion `(x, y, z, w)`.
    pub rotation: [f64; 4],
}

/// A tool path to draw: points (m) in `frame`, a colour and a line width.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ToolPath<'a> {
    /// Entity id ([`PLANNED_PATH`], [`FOLLOWED_PATH`], or the caller's own).
    pub id: &'a str,
    /// Frame the points are given in (the root link).
    pub frame: &'a str,
    /// Points of the strip (m).
    pub points: &'a [[f64; 3]],
    /// RGBA in `[0, 1]`.
    pub color: [f64; 4],
    /// Line width (m).
    pub thickness: f64,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
struct Time {
    sec: u64,
    nsec: u32,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct Xyz {
    x: f64,
    y: f64,
    z: f64,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct Quaternion {
    x: f64,
    y: f64,
    z: f64,
    w: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct TransformMsg {
    timestamp: Time,
    parent_frame_id: String,
    child_frame_id: String,
    translation: Xyz,
    rotation: Quaternion,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct FrameTransformsMsg {
    transforms: Vec<TransformMsg>,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct Pose {
    position: Xyz,
    orientation: Quaternion,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct Color {
    r: f64,
    g: f64,
    b: f64,
    a: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct LinePrimitive {
    /// 0 = LINE_STRIP.
    #[serde(rename = "type")]
    kind: u8,
    pose: Pose,
    thickness: f64,
    scale_invariant: bool,
    points: Vec<Xyz>,
    color: Color,
    colors: Vec<Color>,
    indices: Vec<u32>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct SceneEntity {
    timestamp: Time,
    frame_id: String,
    id: String,
    /// Zero: until replaced.
    lifetime: Time,
    frame_locked: bool,
    lines: Vec<LinePrimitive>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct SceneUpdateMsg {
    deletions: Vec<Value>,
    entities: Vec<SceneEntity>,
}

fn time<W: Write + Seek>(log: &McapLog<W>, topic: &str, t: f64) -> Result<Time, LogError> {
    match seconds_to_ns(t) {
        Some(ns) => Ok(Time { sec: ns / 1_000_000_000, nsec: (ns % 1_000_000_000) as u32 }),
        None => Err(LogError::BadTime { path: log.path().to_path_buf(), topic: topic.to_string(), time: t }),
    }
}

const XYZ: &str =
    r#"{"type": "object", "properties": {"x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}}}"#;

fn time_schema() -> Value {
    json!({"type": "object", "title": "time", "properties": {"sec": {"type": "integer", "minimum": 0}, "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}}})
}

fn quaternion_schema() -> Value {
    json!({"type": "object", "title": "foxglove.Quaternion", "properties": {"x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}, "w": {"type": "number"}}})
}

/// The `foxglove.FrameTransforms` JSON schema (the fields pvc writes; units m).
pub fn frame_transforms_schema() -> Value {
    let xyz: Value = serde_json::from_str(XYZ).unwrap_or(Value::Null);
    json!({
        "title": "foxglove.FrameTransforms",
        "description": "An array of FrameTransform messages (translation in m)",
        "type": "object",
        "properties": {"transforms": {"type": "array", "items": {
            "title": "foxglove.FrameTransform", "type": "object",
            "properties": {
                "timestamp": time_schema(),
                "parent_frame_id": {"type": "string"},
                "child_frame_id": {"type": "string"},
                "translation": xyz,
                "rotation": quaternion_schema()
            }
        }}}
    })
}

/// The `foxglove.SceneUpdate` JSON schema (entities with line primitives; units m).
pub fn scene_update_schema() -> Value {
    let xyz: Value = serde_json::from_str(XYZ).unwrap_or(Value::Null);
    let color = json!({"type": "object", "title": "foxglove.Color", "properties": {"r": {"type": "number"}, "g": {"type": "number"}, "b": {"type": "number"}, "a": {"type": "number"}}});
    let line = json!({
        "title": "foxglove.LinePrimitive", "type": "object",
        "properties": {
            "type": {"title": "foxglove.LineType", "oneOf": [{"title": "LINE_STRIP", "const": 0}, {"title": "LINE_LOOP", "const": 1}, {"title": "LINE_LIST", "const": 2}]},
            "pose": {"type": "object", "title": "foxglove.Pose", "properties": {"position": xyz, "orientation": quaternion_schema()}},
            "thickness": {"type": "number", "minimum": 0},
            "scale_invariant": {"type": "boolean"},
            "points": {"type": "array", "items": xyz},
            "color": color,
            "colors": {"type": "array", "items": color},
            "indices": {"type": "array", "items": {"type": "integer", "minimum": 0}}
        }
    });
    json!({
        "title": "foxglove.SceneUpdate",
        "description": "An update to the entities of a 3D scene (positions in m)",
        "type": "object",
        "properties": {
            "deletions": {"type": "array", "items": {"type": "object"}},
            "entities": {"type": "array", "items": {
                "title": "foxglove.SceneEntity", "type": "object",
                "properties": {
                    "timestamp": time_schema(),
                    "frame_id": {"type": "string"},
                    "id": {"type": "string"},
                    "lifetime": {"type": "object", "title": "duration", "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}}},
                    "frame_locked": {"type": "boolean"},
                    "lines": {"type": "array", "items": line}
                }
            }}
        }
    })
}

/// The two 3D channels of a log.
#[derive(Clone, Copy, Debug)]
pub struct SceneChannels {
    tf: Channel,
    tool_path: Channel,
}

impl SceneChannels {
    /// Adds [`TOPIC_TF`] and [`TOPIC_TOOL_PATH`] to `log`.
    pub fn add<W: Write + Seek>(log: &mut McapLog<W>) -> Result<Self, LogError> {
        let none = Default::default();
        let tf = log.add_channel(TOPIC_TF, "foxglove.FrameTransforms", &frame_transforms_schema(), &none)?;
        let tool_path = log.add_channel(TOPIC_TOOL_PATH, "foxglove.SceneUpdate", &scene_update_schema(), &none)?;
        Ok(Self { tf, tool_path })
    }

    /// Writes the frames at time `t` (s) as one `foxglove.FrameTransforms` message.
    pub fn transforms<W: Write + Seek>(
        &self,
        log: &mut McapLog<W>,
        t: f64,
        frames: &[FrameTransform],
    ) -> Result<(), LogError> {
        let timestamp = time(log, TOPIC_TF, t)?;
        let transforms = frames
            .iter()
            .map(|f| TransformMsg {
                timestamp,
                parent_frame_id: f.parent.clone(),
                child_frame_id: f.child.clone(),
                translation: Xyz { x: f.translation[0], y: f.translation[1], z: f.translation[2] },
                rotation: Quaternion { x: f.rotation[0], y: f.rotation[1], z: f.rotation[2], w: f.rotation[3] },
            })
            .collect();
        log.write(self.tf, t, &FrameTransformsMsg { transforms })
    }

    /// Writes `path` at time `t` (s) as a `foxglove.SceneUpdate` with one line-strip entity.
    pub fn tool_path<W: Write + Seek>(
        &self,
        log: &mut McapLog<W>,
        t: f64,
        path: &ToolPath<'_>,
    ) -> Result<(), LogError> {
        let timestamp = time(log, TOPIC_TOOL_PATH, t)?;
        let [r, g, b, a] = path.color;
        let identity = Pose {
            position: Xyz { x: 0.0, y: 0.0, z: 0.0 },
            orientation: Quaternion { x: 0.0, y: 0.0, z: 0.0, w: 1.0 },
        };
        let line = LinePrimitive {
            kind: 0,
            pose: identity,
            thickness: path.thickness,
            scale_invariant: false,
            points: path.points.iter().map(|p| Xyz { x: p[0], y: p[1], z: p[2] }).collect(),
            color: Color { r, g, b, a },
            colors: Vec::new(),
            indices: Vec::new(),
        };
        let entity = SceneEntity {
            timestamp,
            frame_id: path.frame.to_string(),
            id: path.id.to_string(),
            lifetime: Time { sec: 0, nsec: 0 },
            frame_locked: false,
            lines: vec![line],
        };
        log.write(self.tool_path, t, &SceneUpdateMsg { deletions: Vec::new(), entities: vec![entity] })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_and_tool_paths_read_back_with_the_mcap_crate() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("scene.mcap");
        let mut log = McapLog::new(crate::LogFile::create(&file).unwrap(), &file).unwrap();
        let scene = SceneChannels::add(&mut log).unwrap();
        let (s, c) = (0.5f64.sin(), 0.5f64.cos());
        let frames = vec![
            FrameTransform {
                parent: "base_link".into(),
                child: "link_1".into(),
                translation: [0.0, 0.0, 0.1],
                rotation: [0.0, 0.0, s, c],
            },
            FrameTransform {
                parent: "link_1".into(),
                child: "link_2".into(),
                translation: [1.0, 0.0, 0.0],
                rotation: [0.0, 0.0, 0.0, 1.0],
            },
        ];
        for k in 0..3 {
            scene.transforms(&mut log, 0.004 * k as f64, &frames).unwrap();
        }
        let planned = [[0.0, 0.0, 0.0], [0.1, 0.2, 0.3], [0.2, 0.4, 0.6]];
        let path = ToolPath {
            id: PLANNED_PATH,
            frame: "base_link",
            points: &planned,
            color: [0.0, 0.6, 1.0, 1.0],
            thickness: 0.004,
        };
        scene.tool_path(&mut log, 0.0, &path).unwrap();
        assert!(scene.transforms(&mut log, f64::NAN, &frames).is_err(), "a bad time is an error");
        log.finish().unwrap().commit().unwrap();

        let bytes = std::fs::read(&file).unwrap();
        let (mut tf, mut scenes) = (Vec::new(), Vec::new());
        for message in mcap::MessageStream::new(&bytes).unwrap() {
            let m = message.unwrap();
            let schema = m.channel.schema.as_ref().unwrap();
            assert_eq!((schema.encoding.as_str(), m.channel.message_encoding.as_str()), ("jsonschema", "json"));
            let v: Value = serde_json::from_slice(&m.data).unwrap();
            match (m.channel.topic.as_str(), schema.name.as_str()) {
                (TOPIC_TF, "foxglove.FrameTransforms") => tf.push((m.log_time, v)),
                (TOPIC_TOOL_PATH, "foxglove.SceneUpdate") => scenes.push(v),
                other => panic!("unexpected channel {other:?}"),
            }
        }
        assert_eq!(tf.len(), 3);
        assert_eq!(tf[2].0, 8_000_000, "log time 0.008 s in ns");
        let t = &tf[2].1["transforms"][0];
        assert_eq!((t["parent_frame_id"].as_str(), t["child_frame_id"].as_str()), (Some("base_link"), Some("link_1")));
        assert_eq!((t["timestamp"]["sec"].as_u64(), t["timestamp"]["nsec"].as_u64()), (Some(0), Some(8_000_000)));
        assert_eq!(t["rotation"]["z"].as_f64(), Some(s));
        assert_eq!(t["translation"]["z"].as_f64(), Some(0.1));
        let entity = &scenes[0]["entities"][0];
        assert_eq!((entity["id"].as_str(), entity["frame_id"].as_str()), (Some("planned"), Some("base_link")));
        let line = &entity["lines"][0];
        assert_eq!(line["type"].as_u64(), Some(0), "LINE_STRIP");
        let points: Vec<[f64; 3]> = line["points"]
            .as_array()
            .unwrap()
            .iter()
            .map(|p| [p["x"].as_f64().unwrap(), p["y"].as_f64().unwrap(), p["z"].as_f64().unwrap()])
            .collect();
        assert_eq!(points, planned);
    }
}
