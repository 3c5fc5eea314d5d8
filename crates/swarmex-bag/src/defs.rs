//! The `ros2msg` definitions of the messages swarmex writes, as MCAP schemas carry them (the message's
//! own fields, then each type it uses after a line of `=` and `MSG: package/Type`), so that any MCAP
//! reader (rosbags, Foxglove, `ros2 bag`) can decode them without the packages installed.

const TIME: &str = "int32 sec\nuint32 nanosec";
const HEADER: &str = "builtin_interfaces/Time stamp\nstring frame_id";
const POINT: &str = "float64 x\nfloat64 y\nfloat64 z";
const QUATERNION: &str = "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1";
const POSE: &str = "Point position\nQuaternion orientation";
const VECTOR3: &str = "float64 x\nfloat64 y\nfloat64 z";

fn with(own: &str, deps: &[(&str, &str)]) -> String {
    let mut out = own.to_string();
    for (name, text) in deps {
        out.push_str(&format!("\n{}\nMSG: {name}\n{text}", "=".repeat(80)));
    }
    out.push('\n');
    out
}

/// The definition text of a type swarmex writes, by its `package/msg/Type` name.
pub fn definition(type_name: &str) -> Option<String> {
    Some(match type_name {
        "nav_msgs/msg/OccupancyGrid" => with(
            "std_msgs/Header header\nMapMetaData info\nint8[] data",
            &[
                ("std_msgs/Header", HEADER),
                ("builtin_interfaces/Time", TIME),
                (
                    "nav_msgs/MapMetaData",
                    "builtin_interfaces/Time map_load_time\nfloat32 resolution\nuint32 width\nuint32 height\ngeometry_msgs/Pose origin",
                ),
                ("geometry_msgs/Pose", POSE),
                ("geometry_msgs/Point", POINT),
                ("geometry_msgs/Quaternion", QUATERNION),
            ],
        ),
        "map_msgs/msg/OccupancyGridUpdate" => with(
            "std_msgs/Header header\nint32 x\nint32 y\nuint32 width\nuint32 height\nint8[] data",
            &[("std_msgs/Header", HEADER), ("builtin_interfaces/Time", TIME)],
        ),
        "tf2_msgs/msg/TFMessage" => with(
            "geometry_msgs/TransformStamped[] transforms",
            &[
                (
                    "geometry_msgs/TransformStamped",
                    "std_msgs/Header header\nstring child_frame_id\nTransform transform",
                ),
                ("std_msgs/Header", HEADER),
                ("builtin_interfaces/Time", TIME),
                ("geometry_msgs/Transform", "Vector3 translation\nQuaternion rotation"),
                ("geometry_msgs/Vector3", VECTOR3),
                ("geometry_msgs/Quaternion", QUATERNION),
            ],
        ),
        "nav_msgs/msg/Odometry" => with(
            "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\ngeometry_msgs/TwistWithCovariance twist",
            &[
                ("std_msgs/Header", HEADER),
                ("builtin_interfaces/Time", TIME),
                ("geometry_msgs/PoseWithCovariance", "Pose pose\nfloat64[36] covariance"),
                ("geometry_msgs/Pose", POSE),
                ("geometry_msgs/Point", POINT),
                ("geometry_msgs/Quaternion", QUATERNION),
                ("geometry_msgs/TwistWithCovariance", "Twist twist\nfloat64[36] covariance"),
                ("geometry_msgs/Twist", "Vector3 linear\nVector3 angular"),
                ("geometry_msgs/Vector3", VECTOR3),
            ],
        ),
        _ => return None,
    })
}
