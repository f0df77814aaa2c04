//! ROS 2 type hashes (REP 2011, "RIHS01"): the SHA-256 of a type's description — its
//! fields and those of every type it uses, recursively — serialised as JSON exactly as
//! `rosidl_generator_type_description` (`calculate_type_hash`) writes it. rmw_zenoh puts
//! the hash into every key expression and liveliness token, so a subscriber with another
//! definition of the type never matches: one wrong byte here and ROS sees no topic.
//!
//! The descriptions come from the .msg texts of [`crate::defs`]; constants are not
//! fields, and default values are dropped before hashing (as rosidl does).

use sha2::{Digest, Sha256};
use std::collections::BTreeSet;

/// `sensor_msgs/msg/PointCloud2` → `sensor_msgs::msg::dds_::PointCloud2_`: the type name
/// as DDS (and rmw_zenoh, in key expressions) spells it for CDR payloads.
pub fn dds_type_name(name: &str) -> Option<String> {
    let (pkg, rest) = name.split_once("/msg/")?;
    if pkg.is_empty() || rest.is_empty() || rest.contains('/') {
        return None;
    }
    Some(format!("{pkg}::msg::dds_::{rest}_"))
}

/// `RIHS01_<64 hex digits>` of a type this crate defines; `None` for other types.
pub fn rihs01(name: &str) -> Option<String> {
    rihs01_with(name, &crate::defs::msg_text).ok()
}

/// [`rihs01`] over definitions looked up by `text` (full type name → .msg text), so that
/// tests can hash types this crate does not ship (std_msgs/String of rmw_zenoh's docs).
pub fn rihs01_with(
    name: &str,
    text: &dyn Fn(&str) -> Option<&'static str>,
) -> Result<String, String> {
    let json = description_json(name, text)?;
    let digest = Sha256::digest(json.as_bytes());
    let hex: String = digest.iter().map(|b| format!("{b:02x}")).collect();
    Ok(format!("RIHS01_{hex}"))
}

/// One field: name, FieldType id, array capacity, string capacity, nested type name.
#[derive(Clone, Debug, PartialEq)]
struct Field {
    name: String,
    type_id: u8,
    capacity: u64,
    string_capacity: u64,
    nested: String,
}

/// The hashed JSON: `{"type_description": T, "referenced_type_descriptions": [..]}`,
/// referenced types sorted by name, Python's `json.dumps(separators=(', ', ': '))`.
fn description_json(
    name: &str,
    text: &dyn Fn(&str) -> Option<&'static str>,
) -> Result<String, String> {
    let top = fields_of(name, text)?;
    let mut referenced = BTreeSet::new();
    let mut queue: Vec<String> = top.iter().map(|f| f.nested.clone()).collect();
    while let Some(n) = queue.pop() {
        if n.is_empty() || !referenced.insert(n.clone()) {
            continue;
        }
        queue.extend(fields_of(&n, text)?.into_iter().map(|f| f.nested));
    }
    let mut refs = Vec::new();
    for r in &referenced {
        refs.push(individual_json(r, &fields_of(r, text)?));
    }
    Ok(format!(
        "{{\"type_description\": {}, \"referenced_type_descriptions\": [{}]}}",
        individual_json(name, &top),
        refs.join(", ")
    ))
}

fn individual_json(name: &str, fields: &[Field]) -> String {
    let fields: Vec<String> = fields
        .iter()
        .map(|f| {
            format!(
                "{{\"name\": \"{}\", \"type\": {{\"type_id\": {}, \"capacity\": {}, \"string_capacity\": {}, \"nested_type_name\": \"{}\"}}}}",
                f.name, f.type_id, f.capacity, f.string_capacity, f.nested
            )
        })
        .collect();
    format!(
        "{{\"type_name\": \"{name}\", \"fields\": [{}]}}",
        fields.join(", ")
    )
}

fn fields_of(
    name: &str,
    text: &dyn Fn(&str) -> Option<&'static str>,
) -> Result<Vec<Field>, String> {
    let msg = text(name).ok_or_else(|| format!("no definition of `{name}`"))?;
    let pkg = name.split('/').next().unwrap_or_default();
    let mut fields = Vec::new();
    for (i, raw) in msg.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or_default().trim();
        if line.is_empty() {
            continue;
        }
        let (ty, rest) = line
            .split_once(char::is_whitespace)
            .ok_or_else(|| format!("{name} line {}: `{line}` has no field name", i + 1))?;
        // `TYPE NAME=VALUE` is a constant, not a field (`string<=5 s` has its `=` in the type).
        if rest.contains('=') {
            continue;
        }
        let field_name = rest.split_whitespace().next().unwrap_or_default();
        fields.push(field(pkg, ty, field_name).map_err(|e| format!("{name} line {}: {e}", i + 1))?);
    }
    if fields.is_empty() {
        // rosidl gives an empty message one placeholder member.
        fields.push(field(pkg, "uint8", "structure_needs_at_least_one_member")?);
    }
    Ok(fields)
}

/// FieldType ids of type_description_interfaces/msg/FieldType (the .msg spelling → IDL).
fn base_id(ty: &str) -> Option<u8> {
    Some(match ty {
        "int8" => 2,
        "uint8" | "char" => 3,
        "int16" => 4,
        "uint16" => 5,
        "int32" => 6,
        "uint32" => 7,
        "int64" => 8,
        "uint64" => 9,
        "float32" => 10,
        "float64" => 11,
        "bool" => 15,
        "byte" => 16,
        "string" => 17,
        "wstring" => 18,
        _ => return None,
    })
}

const NESTED: u8 = 1;
const BOUNDED_STRING: u8 = 21;
const BOUNDED_WSTRING: u8 = 22;
/// Added to the element's id for a fixed array, a bounded and an unbounded sequence.
const ARRAY: u8 = 48;
const BOUNDED_SEQUENCE: u8 = 96;
const UNBOUNDED_SEQUENCE: u8 = 144;

fn field(pkg: &str, ty: &str, name: &str) -> Result<Field, String> {
    let number = |s: &str| {
        s.parse::<u64>()
            .map_err(|_| format!("`{ty}`: `{s}` is not a size"))
    };
    let (element, suffix, capacity) = match ty.split_once('[') {
        None => (ty, 0, 0),
        Some((e, rest)) => {
            let inner = rest
                .strip_suffix(']')
                .ok_or_else(|| format!("`{ty}`: unclosed `[`"))?;
            match inner {
                "" => (e, UNBOUNDED_SEQUENCE, 0),
                // rosidl records no capacity for bounded sequences (only for arrays).
                b if b.starts_with("<=") => {
                    number(&b[2..])?;
                    (e, BOUNDED_SEQUENCE, 0)
                }
                n => (e, ARRAY, number(n)?),
            }
        }
    };
    let (type_id, string_capacity, nested) = if let Some(n) = element.strip_prefix("string<=") {
        (BOUNDED_STRING, number(n)?, String::new())
    } else if let Some(n) = element.strip_prefix("wstring<=") {
        (BOUNDED_WSTRING, number(n)?, String::new())
    } else if let Some(id) = base_id(element) {
        (id, 0, String::new())
    } else {
        let full = match element.split_once('/') {
            Some((p, t)) if !t.contains('/') => format!("{p}/msg/{t}"),
            Some(_) => return Err(format!("`{element}` is not a type name")),
            None => format!("{pkg}/msg/{element}"),
        };
        (NESTED, 0, full)
    };
    Ok(Field {
        name: name.to_string(),
        type_id: type_id + suffix,
        capacity,
        string_capacity,
        nested,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// (type, hash) from outside this repository: rmw_zenoh's docs/design.md (String) and
    /// rosidl-generated `*__description.c` files of ROS 2 Jazzy builds in public
    /// repositories (the `*__get_type_hash` / `*__EXPECTED_HASH` bytes).
    const REFERENCE: &[(&str, &str)] = &[
        (
            "sensor_msgs/msg/PointCloud2",
            "9198cabf7da3796ae6fe19c4cb3bdd3525492988c70522628af5daa124bae2b5",
        ),
        (
            "sensor_msgs/msg/PointField",
            "5c6a4750728c2bcfbbf7037225b20b02d4429634732146b742dee1726637ef01",
        ),
        (
            "std_msgs/msg/Header",
            "f49fb3ae2cf070f793645ff749683ac6b06203e41c891e17701b1cb597ce6a01",
        ),
        (
            "builtin_interfaces/msg/Time",
            "b106235e25a4c5ed35098aa0a61a3ee9c9b18d197f398b0e4206cea9acf9c197",
        ),
        (
            "builtin_interfaces/msg/Duration",
            "e8d009f659816f758b75334ee1a9ca5b5c0b859843261f14c7f937349599d93b",
        ),
        (
            "geometry_msgs/msg/Point",
            "6963084842a9b04494d6b2941d11444708d892da2f4b09843b9c43f42a7f6881",
        ),
        (
            "geometry_msgs/msg/Quaternion",
            "8a765f66778c8ff7c8ab94afcc590a2ed5325a1d9a076ffff38fbce36f458684",
        ),
        (
            "geometry_msgs/msg/Vector3",
            "cc12fe83e4c02719f1ce8070bfd14aecd40f75a96696a67a2a1f37f7dbb0765d",
        ),
        (
            "geometry_msgs/msg/Pose",
            "d501954e9476cea2996984e812054b68026ae0bfae789d9a10b23daf35cc90fa",
        ),
        (
            "geometry_msgs/msg/PoseWithCovariance",
            "9a7c0fd234b7f45c6098745ecccd773ca1085670e64107135397aee31c02e1bb",
        ),
        (
            "std_msgs/msg/ColorRGBA",
            "77a7a5b9ae477306097665106e0413ba74440245b1f3d0c6d6405fe5c7813fe8",
        ),
        (
            "sensor_msgs/msg/CompressedImage",
            "15640771531571185e2efc8a100baf923961a4d15d5569652e6cb6691e8e371a",
        ),
        (
            "visualization_msgs/msg/MeshFile",
            "7710ece15a148fb7c9b546364cfb215bb06098087bd6394fe5b73a493508f8c4",
        ),
        (
            "visualization_msgs/msg/UVCoordinate",
            "f27f7ed21fe360c6066944f856b801a0c0d1e94e815b6886444b42d90b196a26",
        ),
        (
            "visualization_msgs/msg/Marker",
            "45b13ccf791f225962bf74e746f9644518855d783a6f42ba0cc14fde2b4f3ce0",
        ),
        (
            "vision_msgs/msg/ObjectHypothesis",
            "51da43cec11c01957a64d1e05a24acd18aae7745ec30b74348ad5f6d634f7f90",
        ),
        (
            "vision_msgs/msg/ObjectHypothesisWithPose",
            "41c12344c0396c48b81df12467c192d99b2a0eb1463c5c37194e4223251c80bc",
        ),
        (
            "vision_msgs/msg/BoundingBox3D",
            "bbb73a65c163d7f9bb29009c7bde9f7faa576bd2d23299c4511d19230dab4698",
        ),
        (
            "vision_msgs/msg/Detection3D",
            "ddd703be132ab0b69d33121f1bb034132bfbb3b0ac5f9fb1516005ba1c8a265b",
        ),
        (
            "vision_msgs/msg/Detection3DArray",
            "793f5eab9595ac1c0da07873cc859db42eae51f0ee76056db8562515d830e018",
        ),
        // From one public source only (an independent CDR encoder's constant), not from
        // rosidl output: it agrees with the Marker hash above.
        (
            "visualization_msgs/msg/MarkerArray",
            "86cb8800b6fb05b5eff1abd7a56f62a5641d3ae9a1c29e78e67e704f1d067dcf",
        ),
    ];

    #[test]
    fn hashes_match_rosidl_for_every_type_we_define() {
        for (name, want) in REFERENCE {
            assert_eq!(
                rihs01(name).unwrap(),
                format!("RIHS01_{want}"),
                "{name}:\n{}",
                description_json(name, &crate::defs::msg_text).unwrap()
            );
        }
        let checked: Vec<&str> = REFERENCE.iter().map(|r| r.0).collect();
        for name in crate::defs::all() {
            assert!(checked.contains(&name), "{name} has no reference hash");
        }
    }

    #[test]
    fn std_msgs_string_matches_the_rmw_zenoh_design_document() {
        let text = |n: &str| (n == "std_msgs/msg/String").then_some("string data\n");
        assert_eq!(
            rihs01_with("std_msgs/msg/String", &text).unwrap(),
            "RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18"
        );
    }

    #[test]
    fn the_hashed_json_is_what_rosidl_writes() {
        let text = |n: &str| (n == "std_msgs/msg/String").then_some("string data\n");
        assert_eq!(
            description_json("std_msgs/msg/String", &text).unwrap(),
            r#"{"type_description": {"type_name": "std_msgs/msg/String", "fields": [{"name": "data", "type": {"type_id": 17, "capacity": 0, "string_capacity": 0, "nested_type_name": ""}}]}, "referenced_type_descriptions": []}"#
        );
    }

    #[test]
    fn field_types_map_to_their_ids() {
        let f = |ty| field("p", ty, "f").unwrap();
        assert_eq!(f("float64[36]").type_id, 59);
        assert_eq!(f("float64[36]").capacity, 36);
        assert_eq!(f("uint8[]").type_id, 147);
        assert_eq!(f("Point[]").type_id, 145);
        assert_eq!(f("Point[]").nested, "p/msg/Point");
        assert_eq!(f("std_msgs/Header").nested, "std_msgs/msg/Header");
        assert_eq!(f("string<=8").type_id, 21);
        assert_eq!(f("string<=8").string_capacity, 8);
        assert_eq!(f("int32[<=4]").type_id, 102);
        assert!(field("p", "int32[x]", "f").is_err());
        assert!(field("p", "a/b/c", "f").is_err());
        let unknown = |_: &str| None;
        assert!(rihs01_with("p/msg/Nope", &unknown).is_err());
    }

    #[test]
    fn dds_names() {
        assert_eq!(
            dds_type_name("sensor_msgs/msg/PointCloud2").unwrap(),
            "sensor_msgs::msg::dds_::PointCloud2_"
        );
        assert!(dds_type_name("PointCloud2").is_none());
        assert!(dds_type_name("a/srv/B").is_none());
    }
}
