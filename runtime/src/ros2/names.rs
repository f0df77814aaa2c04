//! ROS 2 names (design.ros2.org "Topic and Service name mapping", as rcl validates them):
//! a topic name may be absolute (`/a/b`), relative to the node's namespace (`a/b`) or
//! private (`~/a`, under `<namespace>/<node>`). Checked here so that `runtime check`
//! refuses a name ROS would refuse, instead of a topic nobody can subscribe to.

/// Why `name` is not a valid ROS 2 topic name, if it is not.
pub fn check_topic(name: &str) -> Result<(), String> {
    if name.is_empty() {
        return Err("a topic name must not be empty".into());
    }
    if name.contains('{') || name.contains('}') {
        return Err(format!(
            "`{name}`: substitutions (`{{...}}`) are not supported; write the name out"
        ));
    }
    let body = match name.strip_prefix('~') {
        Some("") => return Ok(()),
        Some(rest) if !rest.starts_with('/') => {
            return Err(format!(
                "`{name}`: `~` must be followed by `/` (`~/{rest}`)"
            ));
        }
        Some(rest) => rest,
        None => name,
    };
    check_tokens(name, body)
}

/// Why `ns` is not a valid node namespace: absolute, `/` alone for none.
pub fn check_namespace(ns: &str) -> Result<(), String> {
    if !ns.starts_with('/') {
        return Err(format!(
            "`{ns}`: a namespace must be absolute (start with `/`; `/` for none)"
        ));
    }
    if ns == "/" {
        return Ok(());
    }
    check_tokens(ns, ns)
}

/// Why `name` is not a valid node name: letters, digits and `_`, not starting with a digit.
pub fn check_node_name(name: &str) -> Result<(), String> {
    if name.is_empty() {
        return Err("a node name must not be empty".into());
    }
    if let Some(c) = name
        .chars()
        .find(|c| !(c.is_ascii_alphanumeric() || *c == '_'))
    {
        return Err(format!(
            "`{name}`: `{c}` is not allowed in a node name (letters, digits and `_` only)"
        ));
    }
    if name.starts_with(|c: char| c.is_ascii_digit()) {
        return Err(format!("`{name}`: a node name must not start with a digit"));
    }
    Ok(())
}

/// The rules every slash-separated name shares (`whole` only for messages).
fn check_tokens(whole: &str, body: &str) -> Result<(), String> {
    if let Some(c) = body
        .chars()
        .find(|c| !(c.is_ascii_alphanumeric() || *c == '_' || *c == '/'))
    {
        return Err(format!(
            "`{whole}`: `{c}` is not allowed in a ROS name (letters, digits, `_` and `/` only)"
        ));
    }
    if body.ends_with('/') {
        return Err(format!("`{whole}`: a ROS name must not end with `/`"));
    }
    if body.contains("//") {
        return Err(format!("`{whole}`: a ROS name must not contain `//`"));
    }
    if body.contains("__") {
        return Err(format!("`{whole}`: a ROS name must not contain `__`"));
    }
    let tokens = body.split('/').filter(|t| !t.is_empty());
    if let Some(t) = tokens
        .into_iter()
        .find(|t| t.starts_with(|c: char| c.is_ascii_digit()))
    {
        return Err(format!(
            "`{whole}`: `{t}` starts with a digit, which no part of a ROS name may"
        ));
    }
    Ok(())
}

/// The fully qualified name of a (valid) topic for a node `node` in namespace `ns`.
pub fn resolve(topic: &str, ns: &str, node: &str) -> String {
    let join = |base: &str, rest: &str| {
        if base == "/" {
            format!("/{rest}")
        } else {
            format!("{base}/{rest}")
        }
    };
    if topic.starts_with('/') {
        return topic.to_string();
    }
    if let Some(rest) = topic.strip_prefix('~') {
        let private = join(ns, node);
        return format!("{private}{rest}");
    }
    join(ns, topic)
}
