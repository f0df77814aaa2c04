use super::plan::{Output, plan};
use super::wire::*;
use super::*;
use crate::graph::Graph;

const STRING: &str = "std_msgs::msg::dds_::String_";
const STRING_HASH: &str = "RIHS01_df668c740482bbd48fb39d76a70dfd4bd59db1288021743503259e948f6b1a18";

fn qos(depth: u32) -> Qos {
    Qos {
        reliability: Reliability::Reliable,
        durability: Durability::Volatile,
        history: History::KeepLast,
        depth,
    }
}

fn chatter(depth: u32) -> TopicInfo {
    TopicInfo {
        fqn: "/chatter".into(),
        ros_type: "std_msgs/msg/String".into(),
        dds_type: STRING.into(),
        hash: STRING_HASH.into(),
        qos: qos(depth),
    }
}

fn node(zid: &str, name: &str) -> NodeInfo {
    NodeInfo {
        domain: 2,
        zid: zid.into(),
        node_id: 0,
        enclave: DEFAULT_ENCLAVE.into(),
        namespace: "/".into(),
        name: name.into(),
    }
}

// The examples of rmw_zenoh's docs/design.md, "Topic and Service name mapping" and "Graph Cache".
#[test]
fn key_expressions_are_the_design_documents() {
    assert_eq!(
        topic_keyexpr(0, "/chatter", STRING, STRING_HASH),
        format!("0/chatter/{STRING}/{STRING_HASH}")
    );
    assert_eq!(
        topic_keyexpr(0, "/robot1/chatter", STRING, STRING_HASH),
        format!("0/robot1/chatter/{STRING}/{STRING_HASH}")
    );
    let name = names::resolve("chatter", "/robot1", "talker");
    assert_eq!(
        topic_keyexpr(0, &name, STRING, STRING_HASH),
        format!("0/robot1/chatter/{STRING}/{STRING_HASH}")
    );
    assert_eq!(
        chatter(10).keyexpr(2),
        format!("2/chatter/{STRING}/{STRING_HASH}")
    );
}

#[test]
fn liveliness_tokens_are_the_design_documents() {
    let listener = node("aac3178e146ba6f1fc6e6a4085e77f21", "listener");
    assert_eq!(
        listener.node_token(),
        "@ros2_lv/2/aac3178e146ba6f1fc6e6a4085e77f21/0/0/NN/%/%/listener"
    );
    assert_eq!(
        listener.entity_token(10, EntityKind::Subscription, &chatter(10)),
        format!(
            "@ros2_lv/2/aac3178e146ba6f1fc6e6a4085e77f21/0/10/MS/%/%/listener/%chatter/{STRING}/{STRING_HASH}/::,10:,:,:,,"
        )
    );
    let talker = node("8b20917502ee955ac4476e0266340d5c", "talker");
    assert_eq!(
        talker.entity_token(10, EntityKind::Publisher, &chatter(7)),
        format!(
            "@ros2_lv/2/8b20917502ee955ac4476e0266340d5c/0/10/MP/%/%/talker/%chatter/{STRING}/{STRING_HASH}/::,7:,:,:,,"
        )
    );
    let mut namespaced = node("z", "runtime");
    namespaced.namespace = "/radar".into();
    let mut topic = chatter(10);
    topic.fqn = "/radar/tracks".into();
    assert!(
        namespaced
            .entity_token(3, EntityKind::Publisher, &topic)
            .starts_with("@ros2_lv/2/z/0/3/MP/%/%radar/runtime/%radar%tracks/")
    );
}

#[test]
fn qos_strings_follow_qos_to_keyexpr() {
    assert_eq!(qos_keyexpr(&qos(10)), "::,10:,:,:,,");
    // rmw_zenoh's own defaults leave every field empty; depth 0 means the default (42).
    assert_eq!(qos_keyexpr(&qos(42)), "::,:,:,:,,");
    assert_eq!(qos_keyexpr(&qos(0)), "::,:,:,:,,");
    let q = Qos {
        reliability: Reliability::BestEffort,
        durability: Durability::TransientLocal,
        history: History::KeepAll,
        depth: 5,
    };
    assert_eq!(qos_keyexpr(&q), "2:1:2,5:,:,:,,");
}

#[test]
fn attachment_bytes_are_rmw_zenohs() {
    let a = Attachment {
        sequence_number: 0x0102,
        source_timestamp: 1_700_000_000_000_000_001,
        source_gid: core::array::from_fn(|i| i as u8 + 0xa0),
    };
    let bytes = a.encode();
    assert_eq!(bytes.len(), 33);
    assert_eq!(&bytes[..8], &[0x02, 0x01, 0, 0, 0, 0, 0, 0]);
    assert_eq!(&bytes[8..16], &1_700_000_000_000_000_001i64.to_le_bytes());
    assert_eq!(bytes[16], 16);
    assert_eq!(bytes[17], 0xa0);
    assert_eq!(bytes[32], 0xaf);
    assert_eq!(Attachment::decode(&bytes).unwrap(), a);
    assert!(
        Attachment::decode(&bytes[..32])
            .unwrap_err()
            .contains("33 bytes")
    );
    let mut bad = bytes.clone();
    bad[16] = 24;
    assert!(
        Attachment::decode(&bad)
            .unwrap_err()
            .contains("length byte")
    );
}

#[test]
fn gids_are_xxh3_128_of_the_token() {
    // Reference values from Python `xxhash` (the C reference implementation's bindings):
    // xxh3_128_intdigest(s).to_bytes(16, 'little').
    let ms = format!(
        "@ros2_lv/2/aac3178e146ba6f1fc6e6a4085e77f21/0/10/MS/%/%/listener/%chatter/{STRING}/{STRING_HASH}/::,10:,:,:,,"
    );
    let hex = |g: [u8; 16]| g.iter().map(|b| format!("{b:02x}")).collect::<String>();
    assert_eq!(hex(gid(&ms)), "76148a538308fe55a6c5375462ca1de6");
    assert_eq!(
        hex(gid(
            "@ros2_lv/2/aac3178e146ba6f1fc6e6a4085e77f21/0/0/NN/%/%/listener"
        )),
        "49877999dacb858702d11ac823785912"
    );
    assert_eq!(hex(gid("a")), "1f4e961eb632c6e63468f15a70af6fa9");
    assert_eq!(
        hex(gid(&"x".repeat(300))),
        "5435c87d60b4d1a57abcd72aea375212"
    );
}

#[test]
fn ros_names() {
    for ok in ["tracks", "/velodyne_points", "a/b_c/d1", "~", "~/private"] {
        names::check_topic(ok).unwrap_or_else(|e| panic!("{ok}: {e}"));
    }
    for (bad, why) in [
        ("", "empty"),
        ("a b", "` ` is not allowed"),
        ("a-b", "`-` is not allowed"),
        ("/a/", "end with `/`"),
        ("a//b", "`//`"),
        ("a__b", "`__`"),
        ("1abc", "starts with a digit"),
        ("/a/2b", "`2b` starts with a digit"),
        ("~foo", "`~/foo`"),
        ("{node}/x", "substitutions"),
    ] {
        let e = names::check_topic(bad).unwrap_err();
        assert!(e.contains(why), "{bad}: {e}");
    }
    assert!(
        names::check_namespace("radar")
            .unwrap_err()
            .contains("absolute")
    );
    names::check_namespace("/").unwrap();
    names::check_namespace("/a/b").unwrap();
    assert!(names::check_node_name("my/node").is_err());
    assert!(names::check_node_name("9lives").is_err());
    assert_eq!(
        names::resolve("tracks", "/radar", "runtime"),
        "/radar/tracks"
    );
    assert_eq!(names::resolve("tracks", "/", "runtime"), "/tracks");
    assert_eq!(names::resolve("/points", "/radar", "runtime"), "/points");
    assert_eq!(
        names::resolve("~/debug", "/radar", "runtime"),
        "/radar/runtime/debug"
    );
}

fn graph(ros2: &str) -> Graph {
    let text = format!(
        "name: g\nnodes:\n  source: {{ plugin: synthetic-source }}\n  log: {{ plugin: jsonl-sink, inputs: {{ in: ros/points }} }}\nros2:\n{ros2}"
    );
    serde_yaml::from_str(&text).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

/// `source` has `cloud` (PointCloud) and `truth` (GroundTruth), like radar-sim.
fn outputs(node: &str, port: &str) -> Output {
    match (node, port) {
        ("source", "cloud") => Output::Schema {
            name: "PointCloud".into(),
        },
        ("source", "truth") => Output::Schema {
            name: "GroundTruth".into(),
        },
        ("source", _) => Output::NoSuchPort {
            outputs: vec!["cloud".into(), "truth".into()],
        },
        ("log", _) => Output::NoSuchPort { outputs: vec![] },
        _ => Output::NoSuchNode,
    }
}

fn errors(ros2: &str, env: Option<&str>) -> Vec<String> {
    let mut diags = Vec::new();
    let planned = plan(&graph(ros2), &outputs, env, &mut diags);
    assert_eq!(planned.is_some(), diags.is_empty());
    diags
        .iter()
        .map(|d| format!("{}: {}", d.key, d.msg))
        .collect()
}

const SUB: &str = "  subscribe: [ { topic: /velodyne_points, as: ros/points } ]\n";

#[test]
fn a_good_section_resolves() {
    let mut diags = Vec::new();
    let g = graph(&format!(
        "  namespace: /radar\n  publish: [ {{ from: source/cloud, topic: points, qos: {{ depth: 5 }} }} ]\n{SUB}"
    ));
    let p = plan(&g, &outputs, Some("7"), &mut diags).unwrap();
    assert!(diags.is_empty());
    assert_eq!(p.domain_id, 7);
    assert_eq!(p.publish[0].topic.fqn, "/radar/points");
    assert_eq!(p.publish[0].link_key, "g/main/source/cloud");
    assert_eq!(p.publish[0].topic.qos.depth, 5);
    assert_eq!(
        p.publish[0].topic.keyexpr(7),
        "7/radar/points/sensor_msgs::msg::dds_::PointCloud2_/RIHS01_9198cabf7da3796ae6fe19c4cb3bdd3525492988c70522628af5daa124bae2b5"
    );
    assert_eq!(p.subscribe[0].topic.fqn, "/velodyne_points");
    assert_eq!(p.subscribe[0].consumers, vec!["log".to_string()]);
    assert_eq!(p.subscribe[0].topic.qos, qos(10));
}

#[test]
fn section_and_publish_errors_name_their_key() {
    let cases: &[(&str, Option<&str>, &str)] = &[
        (
            "  domain_id: 233\n",
            None,
            "ros2.domain_id: 233 is out of range",
        ),
        (
            "  namespace: radar\n",
            None,
            "ros2.namespace: `radar`: a namespace must be absolute",
        ),
        (
            "  node_name: a-b\n",
            None,
            "ros2.node_name: `a-b`: `-` is not allowed",
        ),
        (
            "  publish: [ { from: sorce/cloud, topic: p } ]\n",
            None,
            "ros2.publish[0].from: there is no node `sorce`",
        ),
        (
            "  publish: [ { from: source/clod, topic: p } ]\n",
            None,
            "ros2.publish[0].from: node `source` has no output port `clod`",
        ),
        (
            "  publish: [ { from: source/truth, topic: p } ]\n",
            None,
            "ros2.publish[0].from: `source/truth` carries GroundTruth, which has no ROS 2 message",
        ),
        (
            "  publish: [ { from: source/cloud, topic: 9p } ]\n",
            None,
            "ros2.publish[0].topic: `9p`: `9p` starts with a digit",
        ),
        (
            "  publish: [ { from: ros/points, topic: p } ]\n",
            None,
            "would echo the topic",
        ),
        (
            "  publish: [ { from: source/cloud, topic: /velodyne_points } ]\n",
            None,
            "`/velodyne_points` is also the topic of ros2.publish[0]",
        ),
        (
            "  publish: [ { from: source/cloud, topic: p, qos: { durability: transient_local } } ]\n",
            None,
            "ros2.publish[0].qos.durability: transient_local is not supported",
        ),
        (
            "",
            Some("x1"),
            "ros2.domain_id: ROS_DOMAIN_ID=`x1` is not a domain id",
        ),
        (
            "",
            Some("500"),
            "ros2.domain_id (from ROS_DOMAIN_ID=500): 500 is out of range",
        ),
    ];
    for (section, env, want) in cases {
        let errs = errors(&format!("{section}{SUB}"), *env);
        assert!(
            errs.iter().any(|e| e.contains(want)),
            "{section}: want `{want}`, got {errs:?}"
        );
    }
}

#[test]
fn subscription_errors_name_their_key() {
    for (subscription, want) in [
        ("as: source/x", "`source` is a node of the graph"),
        ("as: ros/other", "no node takes `ros/other`"),
        (
            "as: ros/points, timeout_s: -1",
            "timeout_s: must be a positive",
        ),
        ("as: points", "`points` is not `name/port`"),
    ] {
        let errs = errors(
            &format!("  subscribe: [ {{ topic: /a, {subscription} }} ]\n"),
            None,
        );
        assert!(
            errs.iter().any(|e| e.contains(want)),
            "{subscription}: want `{want}`, got {errs:?}"
        );
    }
}

#[test]
fn unknown_keys_and_values_are_refused_by_serde() {
    let text = "name: g\nnodes: {}\nros2: { qos: { reliability: sometimes } }\n";
    assert!(serde_yaml::from_str::<Graph>(text).is_err());
    let text = "name: g\nnodes: {}\nros2: { domain: 3 }\n";
    assert!(serde_yaml::from_str::<Graph>(text).is_err());
}

#[test]
fn a_subscribed_link_feeds_only_pointcloud_inputs() {
    let port = |schema: &str| crate::plugin::PortInfo {
        name: "in".into(),
        schema: schema.into(),
        version: 1,
        required: true,
    };
    super::plan::check_consumer("ros/points", &port("PointCloud"), "k").unwrap();
    let d = super::plan::check_consumer("ros/points", &port("Tracks"), "nodes.t.inputs.in")
        .unwrap_err();
    assert_eq!(d.key, "nodes.t.inputs.in");
    assert!(
        d.msg
            .contains("sends PointCloud@v1, but input `in` takes Tracks@v1"),
        "{}",
        d.msg
    );
}
