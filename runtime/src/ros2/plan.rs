//! The `ros2:` section checked (every problem a [`Diag`] naming its key) and resolved:
//! topics to fully qualified names, ROS types, type hashes and QoS.

use super::names;
use super::wire::{Qos, TopicInfo};
use super::{Durability, History, QosSpec, Reliability, Ros2Spec};
use crate::check::{Diag, link_key, list, suggest};
use crate::graph::Graph;
use crate::plugin::{Kind, PortInfo};
use schemas::{Message, PointCloud};
use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;
use std::time::Duration;

/// Domain ids ROS 2 accepts (what DDS port mapping leaves room for; rmw_zenoh follows).
pub const MAX_DOMAIN_ID: u32 = 232;
/// rclcpp's default depth, used when neither the entry nor the section sets one.
pub const DEFAULT_DEPTH: u32 = 10;

pub struct Ros2Plan {
    pub domain_id: u32,
    pub namespace: String,
    pub node_name: String,
    pub publish: Vec<PlannedPublish>,
    pub subscribe: Vec<PlannedSubscribe>,
}

pub struct PlannedPublish {
    /// `node/port`.
    pub from: String,
    pub from_node: String,
    pub link_key: String,
    pub topic: TopicInfo,
}

pub struct PlannedSubscribe {
    /// `name/port`, the link it feeds.
    pub link: String,
    pub link_key: String,
    /// The nodes that take the link as an input.
    pub consumers: Vec<String>,
    pub topic: TopicInfo,
    pub timeout: Option<Duration>,
}

/// What the graph says about an upstream output (check.rs knows the node kinds).
pub enum Output {
    Schema {
        name: String,
    },
    NoSuchNode,
    NoSuchPort {
        outputs: Vec<String>,
    },
    /// The node's kind did not resolve (already reported).
    Unknown,
}

/// Whether `from` (`a/b`) is the link of a `ros2.subscribe` entry.
pub fn is_subscribed(g: &Graph, from: &str) -> bool {
    g.ros2
        .as_ref()
        .is_some_and(|r| r.subscribe.iter().any(|s| s.link == from))
}

/// An input wired to a subscribed link must take `PointCloud`: every ROS topic the
/// bridge takes in is a PointCloud2.
pub fn check_consumer(from: &str, port: &PortInfo, key: &str) -> Result<(), Diag> {
    let (schema, version) = (PointCloud::SCHEMA.name, PointCloud::SCHEMA.version);
    if port.accepts_any() || (port.schema == schema && port.version == version) {
        return Ok(());
    }
    Err(Diag::new(
        key,
        format!(
            "schema mismatch: `{from}` (a ROS 2 subscription) sends {schema}@v{version}, but input `{}` takes {}",
            port.name,
            port.schema_id()
        ),
    ))
}

/// What `node/port` of the graph is, from the resolved node kinds.
pub fn output_of(g: &Graph, kinds: &BTreeMap<&str, Arc<Kind>>, node: &str, port: &str) -> Output {
    match (g.nodes.contains_key(node), kinds.get(node)) {
        (false, _) => Output::NoSuchNode,
        (true, None) => Output::Unknown,
        (true, Some(k)) => match k.output(port) {
            Some((_, p)) => Output::Schema {
                name: p.schema.clone(),
            },
            None => Output::NoSuchPort {
                outputs: k.outputs.iter().map(|p| p.name.clone()).collect(),
            },
        },
    }
}

/// Check and resolve `ros2:` (None when the graph has none). `env_domain` is the
/// `ROS_DOMAIN_ID` environment variable, used when `domain_id` is unset.
pub fn plan(
    g: &Graph,
    output: &dyn Fn(&str, &str) -> Output,
    env_domain: Option<&str>,
    diags: &mut Vec<Diag>,
) -> Option<Ros2Plan> {
    let spec = g.ros2.as_ref()?;
    let before = diags.len();
    let domain_id = domain(spec, env_domain, diags);
    if let Err(e) = names::check_namespace(&spec.namespace) {
        diags.push(Diag::new("ros2.namespace", e));
    }
    if let Err(e) = names::check_node_name(&spec.node_name) {
        diags.push(Diag::new("ros2.node_name", e));
    }
    // Topic name → the entry that claimed it: one topic, one entry.
    let mut topics: BTreeMap<String, String> = BTreeMap::new();
    let publish = (spec.publish.iter().enumerate())
        .filter_map(|(i, p)| plan_publish(g, spec, i, p, output, &mut topics, diags))
        .collect();
    let mut links = BTreeSet::new();
    let subscribe = (spec.subscribe.iter().enumerate())
        .filter_map(|(i, s)| plan_subscribe(g, spec, i, s, &mut links, &mut topics, diags))
        .collect();
    (diags.len() == before).then(|| Ros2Plan {
        domain_id,
        namespace: spec.namespace.clone(),
        node_name: spec.node_name.clone(),
        publish,
        subscribe,
    })
}

/// `ros2.publish[i]`: its upstream output, the ROS type of what it carries, its topic.
fn plan_publish(
    g: &Graph,
    spec: &Ros2Spec,
    i: usize,
    p: &super::PublishSpec,
    output: &dyn Fn(&str, &str) -> Output,
    topics: &mut BTreeMap<String, String>,
    diags: &mut Vec<Diag>,
) -> Option<PlannedPublish> {
    let key = format!("ros2.publish[{i}]");
    let schema = upstream(g, &key, &p.from, output, diags)?;
    let Some(ros_type) = ros2_msgs::bag::ros2_type(&schema) else {
        diags.push(
            Diag::new(
                format!("{key}.from"),
                format!("`{}` carries {schema}, which has no ROS 2 message", p.from),
            )
            .fix(format!(
                "publish a link of one of: {}",
                ros2_msgs::bag::supported().join(", ")
            )),
        );
        return None;
    };
    let topic = topic(spec, &key, &p.topic, ros_type, &p.qos, topics, diags)?;
    let (from_node, from_port) = p.from.split_once('/').unwrap_or_default();
    Some(PlannedPublish {
        from: p.from.clone(),
        from_node: from_node.to_string(),
        link_key: link_key(&g.name, &g.instance, from_node, from_port),
        topic,
    })
}

/// `ros2.subscribe[i]`: its link name, timeout, consumers (on one host) and topic.
fn plan_subscribe(
    g: &Graph,
    spec: &Ros2Spec,
    i: usize,
    s: &super::SubscribeSpec,
    links: &mut BTreeSet<String>,
    topics: &mut BTreeMap<String, String>,
    diags: &mut Vec<Diag>,
) -> Option<PlannedSubscribe> {
    let key = format!("ros2.subscribe[{i}]");
    let checked = subscription_link(g, &key, &s.link, links).and_then(|parts| match s.timeout_s {
        Some(t) if !(t.is_finite() && t > 0.0) => Err(Diag::new(
            format!("{key}.timeout_s"),
            format!("must be a positive number of seconds, got {t}"),
        )),
        _ => Ok(parts),
    });
    let (name, port) = checked.map_err(|d| diags.push(d)).ok()?;
    let consumers = consumers_on_one_host(g, &key, &s.link)
        .map_err(|d| diags.push(d))
        .ok()?;
    let topic = topic(
        spec,
        &key,
        &s.topic,
        ros2_msgs::cloud::TYPE,
        &s.qos,
        topics,
        diags,
    )?;
    Some(PlannedSubscribe {
        link: s.link.clone(),
        link_key: link_key(&g.name, &g.instance, name, port),
        consumers,
        topic,
        timeout: s.timeout_s.map(Duration::from_secs_f64),
    })
}

/// The `as:` name of a subscription: `name/port`, Zenoh-safe, no node's name, unique.
fn subscription_link<'a>(
    g: &Graph,
    key: &str,
    link: &'a str,
    links: &mut BTreeSet<String>,
) -> Result<(&'a str, &'a str), Diag> {
    let Some((name, port)) = link.split_once('/') else {
        return Err(
            Diag::new(format!("{key}.as"), format!("`{link}` is not `name/port`"))
                .fix("name the link like a node output, e.g. `ros/points`"),
        );
    };
    if [name, port].iter().any(|p| crate::check::bad_key_chars(p)) {
        return Err(Diag::new(
            format!("{key}.as"),
            format!("`{link}`: each part must be a Zenoh key segment (no `/ * $ # ?` or spaces)"),
        ));
    }
    if g.nodes.contains_key(name) {
        return Err(Diag::new(
            format!("{key}.as"),
            format!("`{name}` is a node of the graph, so `{link}` would be ambiguous"),
        )
        .fix("use a name no node has, e.g. `ros/...`"));
    }
    if !links.insert(link.to_string()) {
        return Err(Diag::new(
            format!("{key}.as"),
            format!("`{link}` is named twice"),
        ));
    }
    Ok((name, port))
}

/// The nodes that take `link` as an input; an error when none does or when they are on
/// different hosts (the bridge runs in the process that runs them).
fn consumers_on_one_host(g: &Graph, key: &str, link: &str) -> Result<Vec<String>, Diag> {
    let consumers = consumers(g, link);
    if consumers.is_empty() {
        return Err(Diag::new(
            format!("{key}.as"),
            format!("no node takes `{link}` as an input"),
        )
        .fix(format!(
            "wire it: `inputs: {{ in: {link} }}`, or remove the entry"
        )));
    }
    let hosts: BTreeSet<Option<&str>> = consumers
        .iter()
        .map(|c| g.nodes[c].host.as_deref().or(g.default_host.as_deref()))
        .collect();
    if hosts.len() > 1 {
        return Err(Diag::new(
            format!("{key}.as"),
            format!(
                "`{link}` is taken by nodes on different hosts ({})",
                list(&consumers)
            ),
        )
        .fix("place its consumers on one host: the bridge runs in the process that runs them"));
    }
    Ok(consumers)
}

fn domain(spec: &Ros2Spec, env: Option<&str>, diags: &mut Vec<Diag>) -> u32 {
    let (id, key) = match (spec.domain_id, env.map(str::trim).filter(|e| !e.is_empty())) {
        (Some(id), _) => (id, "ros2.domain_id".to_string()),
        (None, Some(e)) => match e.parse::<u32>() {
            Ok(id) => (id, format!("ros2.domain_id (from ROS_DOMAIN_ID={e})")),
            Err(_) => {
                diags.push(
                    Diag::new(
                        "ros2.domain_id",
                        format!("ROS_DOMAIN_ID=`{e}` is not a domain id"),
                    )
                    .fix(format!(
                        "set ROS_DOMAIN_ID to 0..={MAX_DOMAIN_ID}, or `ros2.domain_id:`"
                    )),
                );
                return 0;
            }
        },
        (None, None) => (0, String::new()),
    };
    if id > MAX_DOMAIN_ID {
        diags.push(Diag::new(
            key,
            format!("{id} is out of range: ROS 2 domain ids are 0..={MAX_DOMAIN_ID}"),
        ));
    }
    id
}

/// The schema of the output `from` names, or a diag.
fn upstream(
    g: &Graph,
    key: &str,
    from: &str,
    output: &dyn Fn(&str, &str) -> Output,
    diags: &mut Vec<Diag>,
) -> Option<String> {
    let Some((node, port)) = from.split_once('/') else {
        diags.push(Diag::new(
            format!("{key}.from"),
            format!("`{from}` is not `node/port`"),
        ));
        return None;
    };
    match output(node, port) {
        Output::Schema { name } => Some(name),
        Output::Unknown => None,
        Output::NoSuchNode if is_subscribed(g, from) => {
            diags.push(Diag::new(
                format!("{key}.from"),
                format!("`{from}` comes from ROS already; publishing it back would echo the topic"),
            ));
            None
        }
        Output::NoSuchNode => {
            let d = Diag::new(format!("{key}.from"), format!("there is no node `{node}`"));
            diags.push(match suggest(node, g.nodes.keys().map(String::as_str)) {
                Some(s) => d.fix(format!("did you mean `{s}/{port}`?")),
                None => d.fix(format!("nodes: {}", list(g.nodes.keys()))),
            });
            None
        }
        Output::NoSuchPort { outputs } => {
            diags.push(
                Diag::new(
                    format!("{key}.from"),
                    format!("node `{node}` has no output port `{port}`"),
                )
                .fix(format!("its outputs: {}", list(&outputs))),
            );
            None
        }
    }
}

/// One entry's topic: name checked and resolved, QoS resolved, no topic used twice.
fn topic(
    spec: &Ros2Spec,
    key: &str,
    name: &str,
    ros_type: &str,
    qos: &QosSpec,
    seen: &mut BTreeMap<String, String>,
    diags: &mut Vec<Diag>,
) -> Option<TopicInfo> {
    if let Err(e) = names::check_topic(name) {
        diags.push(Diag::new(format!("{key}.topic"), e));
        return None;
    }
    let fqn = names::resolve(name, &spec.namespace, &spec.node_name);
    if let Some(other) = seen.insert(fqn.clone(), key.to_string()) {
        diags.push(
            Diag::new(
                format!("{key}.topic"),
                format!("`{fqn}` is also the topic of {other}"),
            )
            .fix("one entry per topic (publishing a topic this graph subscribes to would echo it)"),
        );
        return None;
    }
    let qos = resolve_qos(&spec.qos, qos, &format!("{key}.qos"), diags)?;
    let (Some(dds_type), Some(hash)) = (
        ros2_msgs::type_hash::dds_type_name(ros_type),
        ros2_msgs::type_hash::rihs01(ros_type),
    ) else {
        diags.push(Diag::new(
            key,
            format!("no type hash for {ros_type} (a runtime bug)"),
        ));
        return None;
    };
    Some(TopicInfo {
        fqn,
        ros_type: ros_type.to_string(),
        dds_type,
        hash,
        qos,
    })
}

fn resolve_qos(
    section: &QosSpec,
    entry: &QosSpec,
    key: &str,
    diags: &mut Vec<Diag>,
) -> Option<Qos> {
    let qos = Qos {
        reliability: entry
            .reliability
            .or(section.reliability)
            .unwrap_or(Reliability::Reliable),
        durability: entry
            .durability
            .or(section.durability)
            .unwrap_or(Durability::Volatile),
        history: entry
            .history
            .or(section.history)
            .unwrap_or(History::KeepLast),
        depth: entry.depth.or(section.depth).unwrap_or(DEFAULT_DEPTH),
    };
    if qos.durability == Durability::TransientLocal {
        diags.push(
            Diag::new(
                format!("{key}.durability"),
                "transient_local is not supported: rmw_zenoh serves late joiners from zenoh-ext's \
                 advanced publisher cache, which this runtime does not build",
            )
            .fix("use `durability: volatile`"),
        );
        return None;
    }
    Some(qos)
}

fn consumers(g: &Graph, link: &str) -> Vec<String> {
    g.nodes
        .iter()
        .filter(|(_, n)| n.inputs.values().any(|i| i.from() == link))
        .map(|(id, _)| id.clone())
        .collect()
}
