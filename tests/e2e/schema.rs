//! `runtime schema`: the graph file's JSON Schema, node configs from their declarations.
//! Every shipped graph validates against it (Python `jsonschema`, an independent
//! draft-7 validator, like the one yaml-language-server embeds), and the mistakes an editor
//! should underline do not: a misspelt config key, a wrong type, an unknown top-level key.

use e2e_tests::*;
use std::process::Command;

/// `$RUNTIME_PYTHON` if it imports jsonschema and yaml; skipped (or failed under
/// RUNTIME_REQUIRE_JSONSCHEMA=1) otherwise.
fn python_with_jsonschema() -> Option<String> {
    let python = std::env::var("RUNTIME_PYTHON").unwrap_or_else(|_| "python3".into());
    let ok = Command::new(&python)
        .args(["-c", "import jsonschema, yaml"])
        .output()
        .is_ok_and(|o| o.status.success());
    if ok {
        return Some(python);
    }
    assert!(
        std::env::var_os("RUNTIME_REQUIRE_JSONSCHEMA").is_none(),
        "RUNTIME_REQUIRE_JSONSCHEMA is set but `{python}` cannot import jsonschema and yaml"
    );
    eprintln!("skipped: `{python}` cannot import jsonschema and yaml (set RUNTIME_PYTHON)");
    None
}

const VALIDATE: &str = r#"
import copy, glob, json, sys, jsonschema, yaml
schema = json.load(open(sys.argv[1]))
v = jsonschema.Draft7Validator(schema)
bad = {f: [e.message for e in v.iter_errors(yaml.safe_load(open(f)))] for f in sorted(glob.glob("graphs/*.yaml"))}
bad = {f: e for f, e in bad.items() if e}
g = yaml.safe_load(open("graphs/indoor.yaml"))
def errors(change):
    h = copy.deepcopy(g); change(h)
    return [e.message for e in v.iter_errors(h)]
print(json.dumps({
    "graphs": len(glob.glob("graphs/*.yaml")),
    "bad": bad,
    "misspelt": errors(lambda h: h["nodes"]["cluster"].update(plugin="dbscan", config={"epss": 0.3})),
    "wrong_type": errors(lambda h: h["nodes"]["cluster"].update(plugin="dbscan", config={"eps": "wide"})),
    "unknown_top": errors(lambda h: h.update(nodez={})),
}))
"#;

#[test]
fn every_shipped_graph_validates_and_an_editor_would_underline_the_mistakes() {
    let (_dir, [file]) = scratch(["graph.schema.json"]);
    let o = run_with_timeout(runtime().arg("schema").arg("-o").arg(&file), 60);
    assert!(o.status.success(), "{}", all(&o));
    assert_stderr_has(&o, "yaml-language-server: $schema=");
    let schema: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    assert_eq!(schema["$schema"], "http://json-schema.org/draft-07/schema#");
    let node = &schema["definitions"]["NodeSpec"];
    let dbscan = node["allOf"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["if"]["properties"]["plugin"]["const"] == "dbscan")
        .expect("a case for dbscan");
    let eps = &dbscan["then"]["properties"]["config"]["properties"]["eps"];
    assert_eq!(
        (&eps["type"], &eps["default"]),
        (&"number".into(), &0.2.into())
    );

    let Some(python) = python_with_jsonschema() else {
        return;
    };
    let o = Command::new(python)
        .args(["-c", VALIDATE])
        .arg(&file)
        .current_dir(root())
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", all(&o));
    let r: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert!(r["graphs"].as_u64().unwrap() >= 20, "{r}");
    assert_eq!(
        r["bad"],
        serde_json::json!({}),
        "shipped graphs that do not validate"
    );
    let says = |key: &str, what: &str| {
        r[key]
            .as_array()
            .unwrap()
            .iter()
            .any(|m| m.as_str().unwrap().contains(what))
    };
    assert!(says("misspelt", "'epss' was unexpected"), "{r}");
    assert!(says("wrong_type", "'wide' is not of type 'number'"), "{r}");
    assert!(says("unknown_top", "'nodez' was unexpected"), "{r}");
}
