//! The `ros2msg` schemas of an MCAP ROS 2 bag: a type's .msg definition, then each type it
//! uses (recursively, each once) after a two-line delimiter — 80 `=` and `MSG: pkg/msg/Type`
//! — as rosbag2's docs/message_definition_encoding.md specifies. The definitions are the
//! Humble / Jazzy .msg files (vision_msgs 4.x) without their comments, which the spec lets
//! writers strip; field types are spelled as in the files (`std_msgs/Header`, or the bare
//! name for the same package).

/// (full type name, .msg text, the full names of the types its fields use)
type Def = (&'static str, &'static str, &'static [&'static str]);

const DEFS: &[Def] = &[
    (
        "builtin_interfaces/msg/Time",
        "int32 sec\nuint32 nanosec\n",
        &[],
    ),
    (
        "builtin_interfaces/msg/Duration",
        "int32 sec\nuint32 nanosec\n",
        &[],
    ),
    (
        "std_msgs/msg/Header",
        "builtin_interfaces/Time stamp\nstring frame_id\n",
        &["builtin_interfaces/msg/Time"],
    ),
    (
        "std_msgs/msg/ColorRGBA",
        "float32 r\nfloat32 g\nfloat32 b\nfloat32 a\n",
        &[],
    ),
    (
        "geometry_msgs/msg/Point",
        "float64 x\nfloat64 y\nfloat64 z\n",
        &[],
    ),
    (
        "geometry_msgs/msg/Quaternion",
        "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n",
        &[],
    ),
    (
        "geometry_msgs/msg/Vector3",
        "float64 x\nfloat64 y\nfloat64 z\n",
        &[],
    ),
    (
        "geometry_msgs/msg/Pose",
        "Point position\nQuaternion orientation\n",
        &["geometry_msgs/msg/Point", "geometry_msgs/msg/Quaternion"],
    ),
    (
        "geometry_msgs/msg/PoseWithCovariance",
        "Pose pose\nfloat64[36] covariance\n",
        &["geometry_msgs/msg/Pose"],
    ),
    (
        "sensor_msgs/msg/PointField",
        "uint8 INT8    = 1\nuint8 UINT8   = 2\nuint8 INT16   = 3\nuint8 UINT16  = 4\nuint8 INT32   = 5\nuint8 UINT32  = 6\nuint8 FLOAT32 = 7\nuint8 FLOAT64 = 8\n\nstring name\nuint32 offset\nuint8  datatype\nuint32 count\n",
        &[],
    ),
    (
        "sensor_msgs/msg/PointCloud2",
        "std_msgs/Header header\n\nuint32 height\nuint32 width\n\nPointField[] fields\n\nbool    is_bigendian\nuint32  point_step\nuint32  row_step\nuint8[] data\n\nbool is_dense\n",
        &["std_msgs/msg/Header", "sensor_msgs/msg/PointField"],
    ),
    (
        "sensor_msgs/msg/CompressedImage",
        "std_msgs/Header header\n\nstring format\n\nuint8[] data\n",
        &["std_msgs/msg/Header"],
    ),
    (
        "visualization_msgs/msg/UVCoordinate",
        "float32 u\nfloat32 v\n",
        &[],
    ),
    (
        "visualization_msgs/msg/MeshFile",
        "string filename\n\nuint8[] data\n",
        &[],
    ),
    (
        "visualization_msgs/msg/Marker",
        "int32 ARROW=0\nint32 CUBE=1\nint32 SPHERE=2\nint32 CYLINDER=3\nint32 LINE_STRIP=4\nint32 LINE_LIST=5\nint32 CUBE_LIST=6\nint32 SPHERE_LIST=7\nint32 POINTS=8\nint32 TEXT_VIEW_FACING=9\nint32 MESH_RESOURCE=10\nint32 TRIANGLE_LIST=11\n\nint32 ADD=0\nint32 MODIFY=0\nint32 DELETE=2\nint32 DELETEALL=3\n\nstd_msgs/Header header\nstring ns\nint32 id\nint32 type\nint32 action\ngeometry_msgs/Pose pose\ngeometry_msgs/Vector3 scale\nstd_msgs/ColorRGBA color\nbuiltin_interfaces/Duration lifetime\nbool frame_locked\n\ngeometry_msgs/Point[] points\nstd_msgs/ColorRGBA[] colors\n\nstring texture_resource\nsensor_msgs/CompressedImage texture\nUVCoordinate[] uv_coordinates\n\nstring text\n\nstring mesh_resource\nMeshFile mesh_file\nbool mesh_use_embedded_materials\n",
        &[
            "std_msgs/msg/Header",
            "geometry_msgs/msg/Pose",
            "geometry_msgs/msg/Vector3",
            "std_msgs/msg/ColorRGBA",
            "builtin_interfaces/msg/Duration",
            "geometry_msgs/msg/Point",
            "sensor_msgs/msg/CompressedImage",
            "visualization_msgs/msg/UVCoordinate",
            "visualization_msgs/msg/MeshFile",
        ],
    ),
    (
        "visualization_msgs/msg/MarkerArray",
        "Marker[] markers\n",
        &["visualization_msgs/msg/Marker"],
    ),
    (
        "vision_msgs/msg/ObjectHypothesis",
        "string class_id\nfloat64 score\n",
        &[],
    ),
    (
        "vision_msgs/msg/ObjectHypothesisWithPose",
        "ObjectHypothesis hypothesis\ngeometry_msgs/PoseWithCovariance pose\n",
        &[
            "vision_msgs/msg/ObjectHypothesis",
            "geometry_msgs/msg/PoseWithCovariance",
        ],
    ),
    (
        "vision_msgs/msg/BoundingBox3D",
        "geometry_msgs/Pose center\ngeometry_msgs/Vector3 size\n",
        &["geometry_msgs/msg/Pose", "geometry_msgs/msg/Vector3"],
    ),
    (
        "vision_msgs/msg/Detection3D",
        "std_msgs/Header header\nObjectHypothesisWithPose[] results\nBoundingBox3D bbox\nstring id\n",
        &[
            "std_msgs/msg/Header",
            "vision_msgs/msg/ObjectHypothesisWithPose",
            "vision_msgs/msg/BoundingBox3D",
        ],
    ),
    (
        "vision_msgs/msg/Detection3DArray",
        "std_msgs/Header header\nDetection3D[] detections\n",
        &["std_msgs/msg/Header", "vision_msgs/msg/Detection3D"],
    ),
];

fn find(name: &str) -> Option<&'static Def> {
    DEFS.iter().find(|d| d.0 == name)
}

/// The 80 `=` of the delimiter line.
pub const DELIMITER: &str =
    "================================================================================";

/// The complete `ros2msg` definition of a type this crate writes, e.g.
/// `sensor_msgs/msg/PointCloud2`; `None` for other types.
pub fn ros2msg(name: &str) -> Option<String> {
    let (_, text, _) = find(name)?;
    // Depth-first, each dependency once, in order of first use.
    let mut order: Vec<&str> = Vec::new();
    let mut stack: Vec<&str> = find(name)?.2.iter().rev().copied().collect();
    while let Some(dep) = stack.pop() {
        if order.contains(&dep) {
            continue;
        }
        order.push(dep);
        let (_, _, deps) = find(dep).expect("every dependency is defined (tested)");
        stack.extend(deps.iter().rev().copied().filter(|d| !order.contains(d)));
    }
    let mut out = text.to_string();
    for dep in order {
        let (_, dep_text, _) = find(dep).expect("checked above");
        out += &format!("{DELIMITER}\nMSG: {dep}\n{dep_text}");
    }
    Some(out)
}

/// The .msg text of one type (without its dependencies), e.g. for type hashes.
pub fn msg_text(name: &str) -> Option<&'static str> {
    find(name).map(|d| d.1)
}

/// Every type with a definition here (for tests).
pub fn all() -> impl Iterator<Item = &'static str> {
    DEFS.iter().map(|d| d.0)
}

/// The dependencies of every definition are defined too.
pub fn missing_dependencies() -> Vec<(&'static str, &'static str)> {
    DEFS.iter()
        .flat_map(|(name, _, deps)| deps.iter().map(move |d| (*name, *d)))
        .filter(|(_, d)| find(d).is_none())
        .collect()
}
