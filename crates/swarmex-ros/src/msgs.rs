//! The ROS 2 messages the coordinator reads and writes, field for field as their `.msg` and `.action`
//! definitions give them (CDR encodes a message as its fields in order, so these structs are the wire
//! format). Checked against ros2/common_interfaces (humble, jazzy and rolling: `nav_msgs`,
//! `geometry_msgs`, `std_msgs`, `visualization_msgs`), ros-planning/navigation_msgs (`map_msgs`),
//! ros2/geometry2 (`tf2_msgs`) and ros-navigation/navigation2 (`nav2_msgs`, humble, jazzy, main).

use ros2_client::builtin_interfaces::{Duration, Time};
use ros2_client::{Message, MessageTypeName};
use serde::{Deserialize, Serialize};

/// A message with its ROS 2 type name.
pub trait Typed: Message + Clone + 'static {
    /// Package, as in `nav_msgs`.
    const PACKAGE: &'static str;
    /// Type, as in `OccupancyGrid`.
    const NAME: &'static str;

    /// The DDS type name ros2-client wants.
    fn type_name() -> MessageTypeName {
        MessageTypeName::new(Self::PACKAGE, Self::NAME)
    }
}

macro_rules! typed {
    ($t:ty, $package:literal, $name:literal) => {
        impl Message for $t {}
        impl Typed for $t {
            const PACKAGE: &'static str = $package;
            const NAME: &'static str = $name;
        }
    };
}

/// `std_msgs/Header`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Header {
    /// When the data was taken.
    pub stamp: Time,
    /// The frame it is in.
    pub frame_id: String,
}

impl Header {
    /// A header in `frame` stamped now.
    pub fn now(frame: &str) -> Header {
        Header {
            stamp: Time::now(),
            frame_id: frame.to_string(),
        }
    }
}

/// `geometry_msgs/Point` (also `Vector3`, which has the same fields).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Point {
    /// x, metres.
    pub x: f64,
    /// y, metres.
    pub y: f64,
    /// z, metres.
    pub z: f64,
}

/// `geometry_msgs/Quaternion`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Quaternion {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// z.
    pub z: f64,
    /// w.
    pub w: f64,
}

impl Quaternion {
    /// The rotation by `yaw` radians about z.
    pub fn from_yaw(yaw: f64) -> Quaternion {
        Quaternion {
            x: 0.0,
            y: 0.0,
            z: (yaw / 2.0).sin(),
            w: (yaw / 2.0).cos(),
        }
    }

    /// The rotation's yaw (about z), radians.
    pub fn yaw(&self) -> f64 {
        (2.0 * (self.w * self.z + self.x * self.y))
            .atan2(1.0 - 2.0 * (self.y * self.y + self.z * self.z))
    }
}

/// `geometry_msgs/Pose`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Where.
    pub position: Point,
    /// Which way.
    pub orientation: Quaternion,
}

/// `geometry_msgs/PoseStamped`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PoseStamped {
    /// Frame and time.
    pub header: Header,
    /// The pose.
    pub pose: Pose,
}
typed!(PoseStamped, "geometry_msgs", "PoseStamped");

/// `geometry_msgs/Transform`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Transform {
    /// `geometry_msgs/Vector3 translation`.
    pub translation: Point,
    /// The rotation.
    pub rotation: Quaternion,
}

/// `geometry_msgs/TransformStamped`: the pose of `child_frame_id` in `header.frame_id`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TransformStamped {
    /// The parent frame and time.
    pub header: Header,
    /// The child frame.
    pub child_frame_id: String,
    /// The child's pose in the parent.
    pub transform: Transform,
}

/// `tf2_msgs/TFMessage`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TfMessage {
    /// The transforms.
    pub transforms: Vec<TransformStamped>,
}
typed!(TfMessage, "tf2_msgs", "TFMessage");

/// `nav_msgs/MapMetaData`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct MapMetaData {
    /// When the map was loaded.
    pub map_load_time: Time,
    /// Metres a cell.
    pub resolution: f32,
    /// Cells a row.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// The pose of cell (0, 0)'s corner in the map frame.
    pub origin: Pose,
}

/// `nav_msgs/OccupancyGrid`: row-major from the origin, values 0-100 the occupancy in percent, -1
/// unknown.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct OccupancyGrid {
    /// Frame and time.
    pub header: Header,
    /// Size and placement.
    pub info: MapMetaData,
    /// The cells.
    pub data: Vec<i8>,
}
typed!(OccupancyGrid, "nav_msgs", "OccupancyGrid");

impl OccupancyGrid {
    /// A grid in `frame` stamped `stamp`, its cell (0, 0) at the frame's origin.
    pub fn at_origin(
        frame: &str,
        stamp: Time,
        resolution: f64,
        width: usize,
        height: usize,
        data: Vec<i8>,
    ) -> OccupancyGrid {
        OccupancyGrid {
            header: Header {
                stamp,
                frame_id: frame.into(),
            },
            info: MapMetaData {
                map_load_time: stamp,
                resolution: resolution as f32,
                width: width as u32,
                height: height as u32,
                origin: Pose {
                    position: Point::default(),
                    orientation: Quaternion::from_yaw(0.0),
                },
            },
            data,
        }
    }
}

/// `map_msgs/OccupancyGridUpdate`: a rectangle of a published grid, replaced.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct OccupancyGridUpdate {
    /// Frame and time.
    pub header: Header,
    /// The rectangle's first column.
    pub x: i32,
    /// Its first row.
    pub y: i32,
    /// Its columns.
    pub width: u32,
    /// Its rows.
    pub height: u32,
    /// Its cells, row-major.
    pub data: Vec<i8>,
}
typed!(OccupancyGridUpdate, "map_msgs", "OccupancyGridUpdate");

/// `std_msgs/Bool`.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
pub struct Bool {
    /// The value.
    pub data: bool,
}
typed!(Bool, "std_msgs", "Bool");

/// `std_msgs/String`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Text {
    /// The text.
    pub data: String,
}
typed!(Text, "std_msgs", "String");

/// `geometry_msgs/Point32`.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
pub struct Point32 {
    /// x, metres.
    pub x: f32,
    /// y, metres.
    pub y: f32,
    /// z, metres.
    pub z: f32,
}

/// `geometry_msgs/PolygonStamped`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PolygonStamped {
    /// Frame and time.
    pub header: Header,
    /// `geometry_msgs/Polygon`: its corners.
    pub points: Vec<Point32>,
}
typed!(PolygonStamped, "geometry_msgs", "PolygonStamped");

/// `std_msgs/ColorRGBA`.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
pub struct Color {
    /// Red, 0-1.
    pub r: f32,
    /// Green.
    pub g: f32,
    /// Blue.
    pub b: f32,
    /// Opacity.
    pub a: f32,
}

/// `sensor_msgs/CompressedImage` (a marker's texture; the coordinator sends none).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CompressedImage {
    /// Frame and time.
    pub header: Header,
    /// The format.
    pub format: String,
    /// The bytes.
    pub data: Vec<u8>,
}

/// `visualization_msgs/UVCoordinate`.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
pub struct UvCoordinate {
    /// u.
    pub u: f32,
    /// v.
    pub v: f32,
}

/// `visualization_msgs/MeshFile`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct MeshFile {
    /// Its name.
    pub filename: String,
    /// Its bytes.
    pub data: Vec<u8>,
}

/// `visualization_msgs/Marker` (the layout of humble and later, textures and mesh files included).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Marker {
    /// Frame and time.
    pub header: Header,
    /// Namespace: with `id`, names the marker.
    pub ns: String,
    /// Number in the namespace.
    pub id: i32,
    /// Shape (`Marker::POINTS`, ...).
    pub kind: i32,
    /// `ADD` or `DELETEALL`.
    pub action: i32,
    /// Placement.
    pub pose: Pose,
    /// Size (`geometry_msgs/Vector3`).
    pub scale: Point,
    /// Colour.
    pub color: Color,
    /// How long it stays (0: until replaced).
    pub lifetime: Duration,
    /// Whether it follows its frame.
    pub frame_locked: bool,
    /// The points of a list shape.
    pub points: Vec<Point>,
    /// One colour a point (or none).
    pub colors: Vec<Color>,
    /// Texture resource.
    pub texture_resource: String,
    /// Texture.
    pub texture: CompressedImage,
    /// Texture coordinates.
    pub uv_coordinates: Vec<UvCoordinate>,
    /// Text of a text marker.
    pub text: String,
    /// Mesh resource.
    pub mesh_resource: String,
    /// Mesh file.
    pub mesh_file: MeshFile,
    /// Mesh materials.
    pub mesh_use_embedded_materials: bool,
}

impl Marker {
    /// `SPHERE`.
    pub const SPHERE: i32 = 2;
    /// `CYLINDER`.
    pub const CYLINDER: i32 = 3;
    /// `CUBE_LIST`.
    pub const CUBE_LIST: i32 = 6;
    /// `ADD`.
    pub const ADD: i32 = 0;
    /// `DELETEALL`.
    pub const DELETE_ALL: i32 = 3;

    /// A marker of `kind` in `frame`, namespace `ns`, with nothing in it yet.
    pub fn new(frame: &str, ns: &str, id: i32, kind: i32, scale: f64, color: Color) -> Marker {
        Marker {
            header: Header::now(frame),
            ns: ns.to_string(),
            id,
            kind,
            action: Marker::ADD,
            pose: Pose {
                position: Point::default(),
                orientation: Quaternion::from_yaw(0.0),
            },
            scale: Point {
                x: scale,
                y: scale,
                z: scale,
            },
            color,
            lifetime: Duration::zero(),
            frame_locked: false,
            points: Vec::new(),
            colors: Vec::new(),
            texture_resource: String::new(),
            texture: CompressedImage {
                header: Header::now(frame),
                format: String::new(),
                data: Vec::new(),
            },
            uv_coordinates: Vec::new(),
            text: String::new(),
            mesh_resource: String::new(),
            mesh_file: MeshFile {
                filename: String::new(),
                data: Vec::new(),
            },
            mesh_use_embedded_materials: false,
        }
    }
}

/// `visualization_msgs/MarkerArray`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct MarkerArray {
    /// The markers.
    pub markers: Vec<Marker>,
}
typed!(MarkerArray, "visualization_msgs", "MarkerArray");

/// `nav2_msgs/action/NavigateToPose`'s goal.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct NavigateGoal {
    /// Where to go.
    pub pose: PoseStamped,
    /// The behaviour tree to use (empty: Nav2's default).
    pub behavior_tree: String,
}
impl Message for NavigateGoal {}

/// `nav2_msgs/action/NavigateToPose`'s result as jazzy and later define it (`uint16 error_code`,
/// `string error_msg`). Humble's result is `std_msgs/Empty`: the coordinator reads a result only for its
/// status, which comes before it, so it reads either.
#[derive(Clone, Debug, Default, Serialize)]
pub struct NavigateResult {
    /// 0 when none.
    pub error_code: u16,
    /// Why, in words.
    pub error_msg: String,
}
impl Message for NavigateResult {}

impl<'de> Deserialize<'de> for NavigateResult {
    /// Reads nothing: the fields differ between distributions, and what follows the status is not used.
    fn deserialize<D: serde::Deserializer<'de>>(_: D) -> Result<Self, D::Error> {
        Ok(NavigateResult::default())
    }
}

/// `nav2_msgs/action/NavigateToPose`'s feedback: the fields humble, jazzy and main share, in their
/// order (main adds two tracking errors after them, which are not read).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct NavigateFeedback {
    /// Where the robot is.
    pub current_pose: PoseStamped,
    /// How long it has been going.
    pub navigation_time: Duration,
    /// Nav2's estimate of the time left.
    pub estimated_time_remaining: Duration,
    /// Recoveries so far.
    pub number_of_recoveries: i16,
    /// Metres left along the path.
    pub distance_remaining: f32,
}
impl Message for NavigateFeedback {}

/// A row-major 6 x 6 covariance (`float64[36]`: a fixed array, no length on the wire).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Covariance(pub [f64; 36]);

impl Default for Covariance {
    fn default() -> Self {
        Covariance([0.0; 36])
    }
}

impl Serialize for Covariance {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeTuple;
        let mut t = s.serialize_tuple(36)?;
        for v in &self.0 {
            t.serialize_element(v)?;
        }
        t.end()
    }
}

impl<'de> Deserialize<'de> for Covariance {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Values;
        impl<'de> serde::de::Visitor<'de> for Values {
            type Value = Covariance;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("36 numbers")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<Covariance, A::Error> {
                let mut out = [0.0; 36];
                for (i, v) in out.iter_mut().enumerate() {
                    *v = seq
                        .next_element()?
                        .ok_or_else(|| serde::de::Error::invalid_length(i, &self))?;
                }
                Ok(Covariance(out))
            }
        }
        d.deserialize_tuple(36, Values)
    }
}

/// `geometry_msgs/PoseWithCovariance`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PoseWithCovariance {
    /// The pose.
    pub pose: Pose,
    /// Its covariance.
    pub covariance: Covariance,
}

/// `geometry_msgs/Twist` (two `Vector3`s).
#[derive(Clone, Copy, Debug, Default, Serialize, Deserialize)]
pub struct Twist {
    /// Metres a second.
    pub linear: Point,
    /// Radians a second.
    pub angular: Point,
}

/// `geometry_msgs/TwistWithCovariance`.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct TwistWithCovariance {
    /// The twist.
    pub twist: Twist,
    /// Its covariance.
    pub covariance: Covariance,
}

/// `nav_msgs/Odometry`: the pose of `child_frame_id` in `header.frame_id`, and its twist.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Odometry {
    /// Frame and time.
    pub header: Header,
    /// The robot's frame.
    pub child_frame_id: String,
    /// Its pose.
    pub pose: PoseWithCovariance,
    /// Its velocity.
    pub twist: TwistWithCovariance,
}
typed!(Odometry, "nav_msgs", "Odometry");
