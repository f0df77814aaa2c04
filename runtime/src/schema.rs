//! `runtime schema`: a JSON Schema (draft 7, what yaml-language-server reads) of the graph
//! file, so editors check graphs as they are typed. The file's own keys come from the
//! serde types of `graph.rs` (schemars; doc comments become descriptions); each node's
//! `config` from its kind's declaration on the plugin search path: every key with its
//! default, type and one-line doc, unknown keys refused (as the nodes refuse them).

use crate::plugin::Registry;
use serde_json::{Map, Value, json};

/// The schema for the kinds in `registry`.
pub fn graph_schema(registry: &Registry) -> Value {
    let generator = schemars::generate::SchemaSettings::draft07().into_generator();
    let mut schema = generator
        .into_root_schema_for::<crate::graph::Graph>()
        .to_value();
    let kinds: Vec<(&String, Value)> = registry
        .kinds
        .iter()
        .map(|(name, kind)| {
            (
                name,
                config_schema(&kind.config_defaults, &kind.config_docs),
            )
        })
        .collect();
    if let Some(node) = schema.pointer_mut("/definitions/NodeSpec") {
        let names: Vec<&String> = kinds.iter().map(|(n, _)| *n).collect();
        if let Some(plugin) = node.pointer_mut("/properties/plugin") {
            // Not an enum: a node may come from a library named by `path:`.
            plugin["examples"] = json!(names);
        }
        let cases: Vec<Value> = kinds
            .iter()
            .map(|(name, config)| {
                json!({
                    "if": { "properties": { "plugin": { "const": name } }, "required": ["plugin"] },
                    "then": { "properties": { "config": config } }
                })
            })
            .collect();
        node["allOf"] = Value::Array(cases);
    }
    schema["title"] = json!("runtime graph file");
    schema
}

/// `runtime schema [-o F]`: the graph file's schema with every kind on the search path.
pub fn command(out: Option<std::path::PathBuf>) -> Result<std::process::ExitCode, String> {
    let registry = Registry::scan(crate::plugin::search_dirs());
    for p in &registry.problems {
        tracing::warn!("schema: {p}");
    }
    let text = serde_json::to_string_pretty(&graph_schema(&registry))
        .map_err(|e| format!("schema: {e}"))?;
    match out {
        Some(path) => {
            std::fs::write(&path, text + "\n")
                .map_err(|e| format!("schema: cannot write {}: {e}", path.display()))?;
            tracing::info!(
                "wrote {} ({} node kinds); in a graph file: # yaml-language-server: $schema={}",
                path.display(),
                registry.kinds.len(),
                path.display()
            );
        }
        None => println!("{text}"),
    }
    Ok(std::process::ExitCode::SUCCESS)
}

/// A node kind's `config` object: its declared keys (from their defaults and docs), no
/// others — unless its docs name `…` (a kind that hands the other keys on, e.g.
/// `radar-file` to the reader it picks). A key documented without a default admits anything.
fn config_schema(defaults: &Value, docs: &Map<String, Value>) -> Value {
    let mut properties = Map::new();
    if let Value::Object(keys) = defaults {
        for (key, default) in keys {
            let mut p = of_value(default);
            p["default"] = default.clone();
            properties.insert(key.clone(), p);
        }
    }
    let open = docs.contains_key("…");
    for (key, doc) in docs.iter().filter(|(k, _)| k.as_str() != "…") {
        let p = properties.entry(key.clone()).or_insert_with(|| json!({}));
        if let Some(doc) = doc.as_str() {
            p["description"] = json!(doc);
        }
    }
    json!({ "type": "object", "properties": properties, "additionalProperties": open })
}

/// The type a default value shows. `null` (an optional key) admits anything; nested objects
/// list their keys but admit others (some are maps, e.g. column names).
fn of_value(v: &Value) -> Value {
    match v {
        Value::Null => json!({}),
        Value::Bool(_) => json!({ "type": "boolean" }),
        // Not "integer" for an integer default: a user may write 1 for a float key's 1.0.
        Value::Number(_) => json!({ "type": "number" }),
        Value::String(_) => json!({ "type": "string" }),
        Value::Array(_) => json!({ "type": "array" }),
        Value::Object(keys) => {
            let properties: Map<String, Value> =
                keys.iter().map(|(k, v)| (k.clone(), of_value(v))).collect();
            json!({ "type": "object", "properties": properties })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_config_schema_lists_the_declared_keys_with_types_defaults_and_docs() {
        let defaults = json!({ "eps": 0.2, "min_pts": 4, "name": "x", "on": true, "opt": null, "sensor": { "height": 1.0 } });
        let docs = json!({ "eps": "neighbourhood radius" })
            .as_object()
            .unwrap()
            .clone();
        let s = config_schema(&defaults, &docs);
        assert_eq!(s["additionalProperties"], false);
        let p = &s["properties"];
        assert_eq!(
            (
                &p["eps"]["type"],
                &p["min_pts"]["type"],
                &p["name"]["type"],
                &p["on"]["type"]
            ),
            (
                &json!("number"),
                &json!("number"),
                &json!("string"),
                &json!("boolean")
            )
        );
        assert_eq!(p["eps"]["description"], "neighbourhood radius");
        assert_eq!(p["eps"]["default"], 0.2);
        assert!(
            p["opt"].get("type").is_none(),
            "an optional key admits anything"
        );
        // A kind that hands other keys on (`…` in its docs) admits them; a documented key
        // without a default is listed.
        let docs = json!({ "path": "the file", "sensor": "mounting", "…": "any other key" });
        let s = config_schema(&json!({ "path": "" }), docs.as_object().unwrap());
        assert_eq!(s["additionalProperties"], true);
        assert_eq!(s["properties"]["sensor"]["description"], "mounting");
        assert_eq!(p["sensor"]["properties"]["height"]["type"], "number");
    }
}
